// The runner's grains: pours (generate::Pour) batch by batch, leveling at a stage start, and the
// tracked grains ([[track]]) picked and written row by row.
#include <algorithm>

#include <fmt/format.h>

#include "granum/app/particle_insertion.hpp"
#include "granum/app/runner.hpp"
#include "granum/core/error.hpp"
#include "granum/measure/tracking.hpp"

namespace granum::app {

namespace {

std::string g(double v) { return fmt::format("{:.10g}", v); }

int material_of(const CaseConfig& c, const std::string& name) {
  for (std::size_t k = 0; k < c.materials.size(); ++k)
    if (c.materials[k].m.name == name) return static_cast<int>(k);
  return 0;
}

}  // namespace

std::string track_header(const std::vector<std::int64_t>& ids) {
  std::string h = "time [s],step [-]";
  for (auto id : ids) h += fmt::format(",v.{} [m/s]", id);
  for (auto id : ids) h += fmt::format(",dv.{} [m/s]", id);
  return h;
}

bool Runner::all_poured() const {
  for (const auto& p : st_.pours)
    if (!p.remaining.empty()) return false;
  // pours of later stages have not begun: this stage's are what counts
  return true;
}

void Runner::start_pours(const std::string& stage) {
  sim::Simulation& sim = *b_.sim;
  for (std::size_t k = 0; k < c_.sources.size(); ++k) {
    const ParticleSourceSpec& s = c_.sources[k];
    if (!s.pour || s.stage != stage) continue;
    PourRecord p;
    p.source = static_cast<std::uint32_t>(k);
    p.remaining = pour_diameters(s, c_.simulation.seed, source_stream(k));
    p.drawn = static_cast<std::int64_t>(p.remaining.size());
    p.t0 = sim.time();
    double v = 0;
    for (double d : p.remaining) v += pi / 6 * d * d * d;
    event("pour_start",
          fmt::format("[[particles]] {} ({}): drew {} grains of {:.6g} m^3 ({:.6g} kg); {}", k + 1, s.dist.kind,
                      p.drawn, v, v * c_.materials[static_cast<std::size_t>(material_of(c_, s.material))].m.density,
                      s.batch_every > 0 ? fmt::format("a batch every {:g} s", s.batch_every) : "in one batch"));
    st_.pours.push_back(p);
    pour_batch(st_.pours.back());
  }
}

void Runner::run_pours() {
  const sim::Simulation& sim = *b_.sim;
  const double half = 0.5 * sim.dt();
  for (auto& p : st_.pours) {
    if (p.remaining.empty()) continue;
    const ParticleSourceSpec& s = c_.sources[p.source];
    if (s.batch_every <= 0) continue;
    if (sim.time() < p.t0 + static_cast<double>(p.next_batch) * s.batch_every - half) continue;
    ++p.next_batch;
    pour_batch(p);
  }
}

void Runner::pour_batch(PourRecord& p) {
  sim::Simulation& sim = *b_.sim;
  const ParticleSourceSpec& s = c_.sources[p.source];
  generate::Pour pour(pour_config(s, material_of(c_, s.material), c_.simulation.seed, source_stream(p.source)), {});
  pour.restore(p.remaining, p.counter, static_cast<std::size_t>(p.inserted));
  const ident_t first = sim.particles().next_id();
  // On several ranks the pour places its grains among all ranks' grains (the replica, the same on
  // every rank), and every rank then adds the same new grains to the run, each keeping its own.
  std::unique_ptr<sim::Simulation> all = decomposed() ? sim.replica() : nullptr;
  sim::Simulation& into = all ? *all : sim;
  const std::size_t added = pour.insert_batch(into);
  p.remaining = pour.remaining_diameters();
  p.counter = pour.counter();
  p.inserted = static_cast<std::int64_t>(pour.inserted());
  // the region may reach into a wall: the new grains must leave every wall room
  std::vector<state::ParticleInit> fresh;
  const auto& ps = into.particles();
  for (std::size_t k = 0; k < ps.n_owned(); ++k)
    if (ps.id[k] >= first) fresh.push_back({ps.id[k], ps.radius[k], ps.material[k], ps.x[k], ps.v[k], ps.omega[k]});
  if (all) {
    std::sort(fresh.begin(), fresh.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    for (const auto& g : fresh) sim.add_particle(g);
  }
  check_room(c_, s, fresh, sim, b_.wall_spec);
  event("pour_batch", fmt::format("[[particles]] {}: inserted {} grains ({} of {}, {} left)", p.source + 1, added,
                                  p.inserted, p.drawn, p.remaining.size()));
  if (s.batch_every <= 0 && !p.remaining.empty())
    throw InputError(fmt::format(
        "{}: the pour placed only {} of {} grains in its region in one batch ({} tries per grain); give batch_every "
        "= T [s] to insert the rest in later batches once the first have fallen, or enlarge the region",
        s.where, p.inserted, p.drawn, pour_config(s, 0, 0, 0).max_attempts));
  if (p.remaining.empty())
    event("pour_done", fmt::format("[[particles]] {}: all {} grains inserted", p.source + 1, p.inserted));
}

void Runner::level(const StageSpec& s) {
  sim::Simulation& sim = *b_.sim;
  const auto& p = view().particles();  // all ranks' grains
  std::vector<ident_t> ids;
  double v = 0, m = 0;
  for (index_t k : p.by_id()) {
    const auto i = static_cast<std::size_t>(k);
    const double z = p.x[i].z + (s.remove_by_top ? p.radius[i] : 0);
    if (z > *s.remove_above) {
      ids.push_back(p.id[i]);
      v += 4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i];
      m += p.mass[i];
    }
  }
  const std::size_t before = p.n_owned();
  sim.remove_particles(ids);  // on every rank the same ids
  sim.compute_forces();       // contact rows of the remaining grains, for what is measured before the next step
  st_.removed += static_cast<std::int64_t>(ids.size());
  st_.removed_volume += v;
  st_.removed_mass += m;
  event("leveling",
        fmt::format(
            "removed {} of {} grains with their {} above z = {:.6g} m: volume {:.10g} m^3, mass {:.10g} kg; {} remain",
            ids.size(), before, s.remove_by_top ? "top" : "centre", *s.remove_above, v, m, sim.grain_count()));
}

void Runner::pick_tracks(const std::string& stage) {
  for (std::size_t k = 0; k < c_.tracks.size(); ++k) {
    const TrackSpec& t = c_.tracks[k];
    if (st_.track_picked[k] || !(t.stage == stage || (t.stage.empty() && st_.stage == 0))) continue;
    const sim::Simulation& sim = view();
    std::vector<std::int64_t> ids;
    if (t.nearest) {
      if (sim.particles().n_owned() == 0)
        throw InputError(fmt::format(
            "{}: [[track]] '{}' picks the grain nearest a point at the start of stage '{}', which holds no grains; "
            "give stage = \"...\" (a stage after the pour)",
            t.where, t.name, stage.empty() ? c_.stages[st_.stage].name : stage));
      for (auto id : measure::pick_nearest(sim.particles(), *t.nearest, t.neighbours)) ids.push_back(id);
    } else {
      for (auto id : t.ids) {
        if (sim.particles().slot_of(id) < 0)
          throw InputError(
              fmt::format("{}: [[track]] '{}': no grain has id {} at the start of stage '{}' (ids 0 .. {})", t.where,
                          t.name, id, c_.stages[st_.stage].name, sim.particles().next_id() - 1));
        ids.push_back(id);
      }
    }
    st_.track_ids[k] = ids;
    st_.track_picked[k] = 1;
    tracks_[k] = CsvLog(o_.out / (t.name + ".csv"), track_header(ids));
    std::string list;
    for (auto id : ids) list += fmt::format("{}{}", list.empty() ? "" : " ", id);
    event("track", fmt::format("[[track]] '{}': grains {} ({}.csv)", t.name, list, t.name));
  }
}

void Runner::track_rows() {
  bool any = false;
  for (std::size_t k = 0; k < tracks_.size(); ++k) any |= st_.track_picked[k] != 0;
  if (!any) return;
  const sim::Simulation& sim = view();
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    if (!st_.track_picked[k]) continue;
    std::vector<ident_t> ids(st_.track_ids[k].begin(), st_.track_ids[k].end());
    const auto t = measure::sample_tracked(sim.particles(), ids);
    std::string row = fmt::format("{},{}", g(sim.time()), sim.step_count());
    for (double v : t.speed) row += fmt::format(",{:.10g}", v);
    for (double v : t.difference) row += fmt::format(",{:.10g}", v);
    tracks_[k].add_row(row);
  }
}

}  // namespace granum::app
