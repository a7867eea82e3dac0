#include "granum/sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "granum/core/error.hpp"
#include "granum/integrate/time_step.hpp"
#include "granum/integrate/velocity_verlet.hpp"
#include "granum/parallel/reduce.hpp"
#include "granum/sim/drift_kernel_simd.hpp"
#include "granum/sim/pair_kernel_simd.hpp"

namespace granum::sim {

Simulation::Simulation(state::MaterialTable materials, SimulationConfig cfg)
    : materials_(std::move(materials)), cfg_(std::move(cfg)) {
  if (!(cfg_.dt > 0)) throw std::invalid_argument("time step must be > 0");
  cells_.set_parallel_min(cfg_.parallel_min);
  team_ = std::make_unique<Team>(1);  // until prepare() reads the thread count
  cells_.set_team(team_.get());
  // History parts the configured models keep (Law::keeps_roll, keeps_state; sim/contact_table.hpp).
  contact::dispatch(cfg_.law, [&]<class Law>() {
    pc_.hist.keep_roll = wc_.hist.keep_roll = Law::keeps_roll;
    pc_.hist.keep_state = wc_.hist.keep_state = Law::keeps_state;
    return 0;
  });
}

int Simulation::add_wall(const walls::Wall& w) {
  walls_.push_back(w);
  prepared_ = false;
  need_rebuild_ = true;
  return static_cast<int>(walls_.size()) - 1;
}

ident_t Simulation::add_particle(const state::ParticleInit& init) {
  ++revision_;
  if (decomposed()) {
    // Every rank makes this call; the rank that owns the position keeps the grain (before the first
    // cut: the rank of its id), and all take the same id.
    const ident_t id = init.id >= 0 ? init.id : p_.next_id();
    const int owner = slabs_cut_ ? dec_.slabs.owner(init.x[dec_.slabs.axis]) : static_cast<int>(id % comm_->size());
    if (prepared_ && init.radius < r_min_) prepared_ = false;
    if (prepared_ && init.radius > r_max_) prepared_ = false;
    need_rebuild_ = true;
    if (owner != comm_->rank()) {
      p_.set_next_id(std::max(p_.next_id(), id + 1));
      return id;
    }
    hold_rows_by_id();  // adding drops the ghosts, which the rows refer to
    state::ParticleInit g = init;
    g.id = id;
    p_.add(g, materials_[init.material].density);
    sort_all_by_id();
    return id;
  }
  const ident_t id = p_.add(init, materials_[init.material].density);
  need_rebuild_ = true;
  if (prepared_ && init.radius < r_min_) prepared_ = false;
  return id;
}

void Simulation::remove_particles(const std::vector<ident_t>& ids) {
  ++revision_;
  std::vector<index_t> slots;
  for (ident_t id : ids) {
    const index_t s = p_.slot_of(id);
    if (s >= 0) slots.push_back(s);
  }
  if (decomposed()) {
    // every rank: the gathered wall rows lose the removed grains, as the serial rows do
    std::vector<ident_t> gone(ids);
    std::sort(gone.begin(), gone.end());
    std::erase_if(all_wall_rows_, [&](const WallRow& r) { return std::binary_search(gone.begin(), gone.end(), r.id); });
    if (!slots.empty()) remove_owned(ids, slots);
    return;
  }
  if (slots.empty()) return;
  // The rows keep their slots valid until the rebuild that need_rebuild_ asks for: the survivors'
  // slots move down (ParticleStore::remove keeps the order), a row with a removed side ends as a
  // separated pair (its history goes with the grain). The rebuild reads the rows' keys from the
  // slots, and so may anything that reads the rows before it.
  std::vector<index_t> to(p_.size(), 0);
  for (index_t s : slots) to[static_cast<std::size_t>(s)] = -1;
  index_t next = 0;
  for (auto& t : to) t = t < 0 ? -1 : next++;
  // The rows of a removed first grain join the rows of the survivor before it (or after it, at
  // the start) as pairs (i, i), which never touch (pair_forces: dist2 == 0), as do the rows whose
  // second grain was removed.
  const std::size_t old_n = pc_.first.empty() ? 0 : pc_.first.size() - 1;
  std::vector<std::int32_t> first{0};
  std::vector<index_t> was;  // old first slot of each new owner
  for (std::size_t s = 0; s < old_n; ++s) {
    if (to[s] < 0) continue;
    if (to[s] > 0) first.push_back(pc_.first[s]);
    was.push_back(static_cast<index_t>(s));
  }
  first.push_back(static_cast<std::int32_t>(pc_.size()));
  if (was.empty()) {
    pc_.resize(0);
    first.assign(1, 0);
  }
  for (std::size_t t = 0; t + 1 < first.size(); ++t)
    for (auto r = static_cast<std::size_t>(first[t]); r < static_cast<std::size_t>(first[t + 1]); ++r) {
      const bool own = r >= static_cast<std::size_t>(pc_.first[static_cast<std::size_t>(was[t])]) &&
                       r < static_cast<std::size_t>(pc_.first[static_cast<std::size_t>(was[t]) + 1]);
      const index_t j = to[static_cast<std::size_t>(pc_.j[r])];
      if (own && j >= 0) {
        pc_.j[r] = j;
        continue;
      }
      pc_.j[r] = static_cast<index_t>(t);
      pc_.touching[r] = 0;
      pc_.hist.clear(r);
      pc_.f[r] = pc_.t_j[r] = {};
    }
  pc_.first.swap(first);
  for (std::size_t r = 0; r < wc_.size(); ++r) {
    const index_t k = to[static_cast<std::size_t>(wc_.p[r])];
    wc_.p[r] = k >= 0 ? k : 0;
    if (k >= 0) continue;
    wc_.touching[r] = 0;
    wc_.hist.clear(r);
    wc_.f[r] = wc_.t[r] = {};
    wc_.overlap[r] = 0;
  }
  // a bond of a removed grain has no slots until the rebuild marks it removed
  for (std::size_t r = 0; r < bonds_.size(); ++r) {
    const index_t i = bonds_.i[r], j = bonds_.j[r];
    const index_t ti = i >= 0 ? to[static_cast<std::size_t>(i)] : -1,
                  tj = j >= 0 ? to[static_cast<std::size_t>(j)] : -1;
    bonds_.i[r] = ti >= 0 && tj >= 0 ? ti : -1;
    bonds_.j[r] = ti >= 0 && tj >= 0 ? tj : -1;
  }
  p_.remove(slots);
  need_rebuild_ = true;
}

void Simulation::prepare(const Simulation* like) {
  if (like && like->prepared_ && like->walls_.size() == walls_.size()) {
    // the pair parameters of the same materials and walls (Tsuji's damping is solved for, which
    // takes milliseconds: a replica for each series row must not)
    pairs_ = like->pairs_;
    pair_table_simd_ = like->pair_table_simd_;
    wall_pairs_ = like->wall_pairs_;
    wall_pair_table_simd_ = like->wall_pair_table_simd_;
  } else {
    prepare_pairs();
  }
  r_min_ = std::numeric_limits<real_t>::max();
  r_max_ = 0;
  for (std::size_t k = 0; k < p_.n_owned(); ++k) {
    r_min_ = std::min(r_min_, p_.radius[k]);
    r_max_ = std::max(r_max_, p_.radius[k]);
  }
  if (decomposed()) {  // of all ranks (every rank prepares at the same call)
    r_min_ = comm_->min(r_min_);
    r_max_ = comm_->max(r_max_);
  }
  if (r_min_ == std::numeric_limits<real_t>::max()) r_min_ = 0;
  skin_ = cfg_.skin > 0 ? cfg_.skin : 0.2 * r_min_;
  // the thread count of the caller's OpenMP setting (--threads), as an OpenMP loop here would use
  if (team_->size() != omp_get_max_threads()) {
    team_ = std::make_unique<Team>(omp_get_max_threads());
    cells_.set_team(team_.get());
  }
  prepared_ = true;
}

void Simulation::prepare_pairs() {
  const int nm = materials_.size();
  pairs_.resize(static_cast<std::size_t>(nm * nm));
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      if (b < a) {
        pairs_[static_cast<std::size_t>(a * nm + b)] = pairs_[static_cast<std::size_t>(b * nm + a)];
        continue;
      }
      state::PairParams pp = materials_.mix(a, b);
      contact::prepare_pair(cfg_.law, pp);
      pairs_[static_cast<std::size_t>(a * nm + b)] = pp;
    }
  pair_table_simd_ = simd_pair_table(pairs_);
  wall_pairs_.resize(walls_.size() * static_cast<std::size_t>(nm));
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (int m = 0; m < nm; ++m)
      wall_pairs_[w * static_cast<std::size_t>(nm) + static_cast<std::size_t>(m)] =
          pairs_[static_cast<std::size_t>(walls_[w].material * nm + m)];
  wall_pair_table_simd_ = simd_pair_table(wall_pairs_);
}

// ---------------------------------------------------------------------------------------------
// One time step. The physics order, in one screen:
void Simulation::step() {
  if (!prepared_) prepare();
  if (!forces_valid_) compute_forces();
  const auto t0 = PhaseClock::now();
  update_walls();  // prescribed or controlled wall motion over [t, t+dt]
  const auto t1 = PhaseClock::now();
  const real_t moved = first_half();  // half kick, drift, rotate, periodic wrap
  const auto t2 = PhaseClock::now();
  auto t3 = t2;
  const bool due = decomposed() ? any_rank(neighbor_update_due(moved)) : neighbor_update_due(moved);
  if (!due && decomposed()) refresh_ghosts();  // a rebuild brings them anew
  if (due) {
    rebuild();  // neighbour list and rows, history kept by id key
    t3 = PhaseClock::now();
    ++times_.rebuilds;
  }
  pair_forces();  // particle-particle rows
  const auto t4 = PhaseClock::now();
  wall_forces();  // particle-wall rows and wall totals
  const auto t5 = PhaseClock::now();
  bond_forces(true);  // parallel-bond rows (not from the Verlet list)
  const auto t6 = PhaseClock::now();
  gather(true);  // per-grain sums in fixed order, gravity, local damping; then, in the same
                 // pass, second_half: half kick, blow-up checks
  const auto t7 = PhaseClock::now();
  times_.walls += seconds_between(t0, t1) + seconds_between(t4, t5);
  times_.integration += seconds_between(t1, t2);
  times_.neighbor += seconds_between(t2, t3);
  times_.contacts += seconds_between(t3, t4);
  times_.bonds += seconds_between(t5, t6);
  times_.gather += seconds_between(t6, t7);
  ++times_.steps;
  time_ += cfg_.dt;
  ++step_;
  ++revision_;
}
// ---------------------------------------------------------------------------------------------

void Simulation::compute_forces() {
  if (!prepared_) prepare();
  rebuild();
  pair_forces();
  wall_forces();
  bond_forces(false);
  gather(false);
  if (decomposed()) diag_.max_overlap_ratio = comm_->max(diag_.max_overlap_ratio);
  forces_valid_ = true;
  ++revision_;
}

void Simulation::update_walls() {
  const real_t dt = cfg_.dt;
  for (auto& w : walls_) {
    // velocity at mid-step, so a ramp moves the wall by the integral of v over the step
    w.velocity = w.motion.velocity_at(time_ + 0.5 * dt);
    const Vec3 dx = w.velocity * dt;
    w.point += dx;
    w.displacement += dx;
  }
}

real_t Simulation::first_half() {
  const real_t h = 0.5 * cfg_.dt, dt = cfg_.dt;
  const std::size_t n = p_.n_owned();
  const bool track = displacement_tracked() && !need_rebuild_;
  const bool as_float = !x_at_rebuild_f_.empty();
  const Vec3 ref = x_ref_;
  auto x0 = [&](std::size_t k) {
    if (!as_float) return x_at_rebuild_[k];
    const Vec3f& f = x_at_rebuild_f_[k];
    return Vec3{ref.x + static_cast<real_t>(f.x), ref.y + static_cast<real_t>(f.y), ref.z + static_cast<real_t>(f.z)};
  };
  // |x - x_at_rebuild| <= |x - x0| + x_ref_error_ (x0: the stored position, x_ref_error_ its largest error)
  const real_t err = track ? x_ref_error_ : 0;
  auto grain = [&](std::size_t k, real_t & m2) __attribute__((always_inline)) {
    p_.v[k] += (h * p_.inv_mass[k]) * p_.force[k];
    p_.omega[k] += (h * p_.inv_inertia[k]) * p_.torque[k];
    p_.x[k] += dt * p_.v[k];
    p_.q[k] = rotate_by(p_.q[k], p_.omega[k], dt);
    cfg_.domain.wrap(p_.x[k]);
    // displacement since the last rebuild, minimum image (a wrapped grain has not moved by L)
    if (track) m2 = std::max(m2, norm2(cfg_.domain.separation(x0(k), p_.x[k])));
  };
  if (!(cfg_.simd && simd_enabled()))
    return err + std::sqrt(max_over(n, grain_at_, [&](std::size_t lo, std::size_t hi) {
             real_t m2 = 0;
             for (std::size_t k = lo; k < hi; ++k) grain(k, m2);
             return m2;
           }));
  // Whole vectors, the rest by the loop above: the same bits (sim/drift_kernel_simd.hpp).
  DriftRows rows;
  rows.v = p_.v.data();
  rows.omega = p_.omega.data();
  rows.x = p_.x.data();
  rows.q = p_.q.data();
  rows.force = p_.force.data();
  rows.torque = p_.torque.data();
  rows.inv_mass = p_.inv_mass.data();
  rows.inv_inertia = p_.inv_inertia.data();
  rows.x_at_rebuild = track && !as_float ? x_at_rebuild_.data() : nullptr;
  rows.x_at_rebuild_f = track && as_float ? x_at_rebuild_f_.data() : nullptr;
  rows.x_ref = ref;
  rows.dt = dt;
  rows.dom = cfg_.domain;
  return err + std::sqrt(max_over(n, grain_at_, [&](std::size_t lo, std::size_t hi) {
           real_t m2 = 0;
           for (std::size_t k = drift_kernel_simd(rows, lo, hi, m2); k < hi; ++k) grain(k, m2);
           return m2;
         }));
}

bool Simulation::neighbor_update_due(real_t moved) const {
  if (need_rebuild_ || !displacement_tracked()) return true;
  real_t maxw = 0;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    maxw = std::max(maxw, norm(walls_[w].displacement - wall_at_rebuild_[w]));
  // pairs: both grains may move toward each other; walls: grain and wall
  return 2 * moved > skin_ || moved + maxw > skin_;
}

// The half kick itself is done per grain inside gather(true), in its pass over the grains.
void Simulation::check_step(real_t vmax2, int bad) {
  const bool overlap = diag_.max_overlap_ratio > cfg_.max_overlap;  // of this rank's rows
  const bool fast = std::sqrt(vmax2) * cfg_.dt > cfg_.max_step_travel * r_min_;
  if (decomposed()) {
    // One exact reduction: the largest overlap of all ranks (the diagnostics are the run's), or
    // +inf when a rank has a bad or too fast grain. A decomposed run stops on every rank together;
    // the rank whose grains went wrong names them, the others say so (kOtherRankBlewUp).
    const real_t all = comm_->max(bad || fast ? std::numeric_limits<real_t>::infinity() : diag_.max_overlap_ratio);
    if (!std::isinf(all)) diag_.max_overlap_ratio = all;
    if (!(all > cfg_.max_overlap)) return;
  }
  if (bad) blow_up("a position or velocity is not finite (NaN or inf)");
  if (overlap) blow_up("overlap above max_overlap");
  if (fast) blow_up("a grain moves too far in one step");
  if (decomposed()) blow_up(std::string(kOtherRankBlewUp) + " (its report comes from that rank)");
}

void Simulation::blow_up(const std::string& what) const {
  std::ostringstream s;
  s.precision(4);
  s << "numerical blow-up at step " << step_ << ", t = " << time_ << " s: " << what << ".\n";
  // worst grains: largest overlap and largest speed, and any non-finite one
  real_t worst = -1;
  std::size_t wr = 0;
  const std::vector<index_t> row_i = pc_.first_grains();
  for (std::size_t r = 0; r < pc_.size(); ++r) {
    if (!pc_.touching[r]) continue;
    const real_t ratio = pair_overlap(r, row_i[r]) / std::min(p_.radius[row_i[r]], p_.radius[pc_.j[r]]);
    if (ratio > worst) {
      worst = ratio;
      wr = r;
    }
  }
  for (std::size_t r = 0; r < wc_.size(); ++r) {
    const real_t ratio = wc_.overlap[r] / p_.radius[wc_.p[r]];
    if (ratio > worst) {
      worst = ratio;
      wr = pc_.size() + r;
    }
  }
  if (worst > 0) {
    if (wr < pc_.size())
      s << "  largest overlap: grains " << p_.id[static_cast<std::size_t>(row_i[wr])] << " and "
        << p_.id[static_cast<std::size_t>(pc_.j[wr])] << ", delta = " << pair_overlap(wr, row_i[wr]) << " m = " << worst
        << " of the smaller radius (limit max_overlap = " << cfg_.max_overlap << ")\n";
    else
      s << "  largest overlap: grain " << wc_.id[wr - pc_.size()] << " on wall '"
        << walls_[static_cast<std::size_t>(wc_.w[wr - pc_.size()])].name
        << "', delta = " << wc_.overlap[wr - pc_.size()] << " m = " << worst
        << " of its radius (limit max_overlap = " << cfg_.max_overlap << ")\n";
  }
  real_t vmax = -1;
  std::size_t kv = 0;
  for (std::size_t k = 0; k < p_.n_owned(); ++k) {
    const real_t v = norm(p_.v[k]);
    if (!(v <= vmax)) {
      vmax = v;
      kv = k;
    }
    if (!isfinite(p_.x[k]) || !std::isfinite(v)) {
      kv = k;
      vmax = v;
      break;
    }
  }
  if (p_.n_owned())
    s << "  fastest grain: id " << p_.id[kv] << ", |v| = " << vmax << " m/s, moves " << vmax * cfg_.dt
      << " m per step (limit " << cfg_.max_step_travel << " R_min = " << cfg_.max_step_travel * r_min_ << " m)\n";
  const real_t dtr = rayleigh_step();
  s << "  time step dt = " << cfg_.dt << " s = " << (dtr > 0 ? cfg_.dt / dtr : 0) << " of the Rayleigh step " << dtr
    << " s; a step above about 0.3 of it, too soft walls, or too fast loading"
    << " are the usual causes";
  throw BlowUpError(s.str());
}

real_t Simulation::rayleigh_step() const {
  real_t best = 0;
  for (std::size_t k = 0; k < p_.n_owned(); ++k) {
    const auto& m = materials_[p_.material[k]];
    const real_t t = integrate::rayleigh_step(p_.radius[k], m.density, m.shear_modulus(), m.nu);
    if (best == 0 || t < best) best = t;
  }
  if (decomposed()) best = comm_->min(best > 0 ? best : std::numeric_limits<real_t>::infinity());
  return std::isfinite(best) ? best : 0;
}

std::int64_t Simulation::grain_count() const {
  const auto n = static_cast<std::int64_t>(p_.n_owned());
  return decomposed() ? comm_->sum(n) : n;
}

// Per-grain values summed in id order over all ranks: the serial sum's bits (parallel/reduce.hpp).
template <class F>
real_t Simulation::sum_in_id_order(F&& value) const {
  if (!decomposed()) {
    real_t e = 0;
    for (index_t s : p_.by_id()) e += value(static_cast<std::size_t>(s));
    return e;
  }
  std::vector<ident_t> ids(p_.n_owned());
  std::vector<Vec3> v(p_.n_owned());
  for (std::size_t k = 0; k < p_.n_owned(); ++k) {
    ids[k] = p_.id[k];
    v[k] = {value(k), 0, 0};
  }
  return parallel::sum_by_id(ids, v, *comm_).x;
}

real_t Simulation::kinetic_energy() const {
  return sum_in_id_order([&](std::size_t s) { return 0.5 * p_.mass[s] * norm2(p_.v[s]); });
}

real_t Simulation::rotational_energy() const {
  return sum_in_id_order([&](std::size_t s) { return 0.5 / p_.inv_inertia[s] * norm2(p_.omega[s]); });
}

real_t Simulation::max_speed() const {
  real_t v = 0;
  for (std::size_t k = 0; k < p_.n_owned(); ++k) v = std::max(v, norm2(p_.v[k]));
  return std::sqrt(decomposed() ? comm_->max(v) : v);
}

std::int64_t Simulation::contact_count() const {
  std::int64_t c = 0;
  if (decomposed() && pending_) {  // rows held by id (a grain added or removed here): the touching ones
    for (const auto& h : pending_pairs_) c += p_.slot_of(h.a) >= 0;
    return comm_->sum(c);
  }
  // The rows of owned first grains: a pair counted on the rank of its lower id. Rows come grouped by
  // first slot, owned slots first; grains added since the last rebuild have no rows yet.
  const std::size_t last = std::min(p_.n_owned(), pc_.first.empty() ? 0 : pc_.first.size() - 1);
  const std::size_t end = pc_.first.empty() ? 0 : static_cast<std::size_t>(pc_.first[last]);
  for (std::size_t r = 0; r < end; ++r) c += pc_.touching[r];
  return decomposed() ? comm_->sum(c) : c;
}

std::int64_t Simulation::wall_contact_count() const {
  std::int64_t c = 0;
  if (decomposed() && pending_) {  // as contact_count()
    for (const auto& h : pending_walls_) c += p_.slot_of(h.a) >= 0;
    return comm_->sum(c);
  }
  for (auto t : wc_.touching) c += t;
  return decomposed() ? comm_->sum(c) : c;
}

real_t Simulation::coordination_number() const {
  const std::int64_t n = grain_count();
  return n ? 2.0 * static_cast<real_t>(contact_count()) / static_cast<real_t>(n) : 0;
}

std::vector<Simulation::SavedPairHistory> Simulation::saved_pair_history() const {
  // restored but not yet stepped: the contact rows are not built yet, the history waits here
  if (pending_) return pending_pairs_;
  std::vector<SavedPairHistory> out;
  for (std::size_t k = 0; k + 1 < pc_.first.size() && k < p_.n_owned(); ++k)
    for (auto r = static_cast<std::size_t>(pc_.first[k]); r < static_cast<std::size_t>(pc_.first[k + 1]); ++r)
      if (pc_.touching[r]) out.push_back({p_.id[k], p_.id[static_cast<std::size_t>(pc_.j[r])], pc_.hist.get(r)});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.a != b.a ? a.a < b.a : a.b < b.b; });
  return out;
}

std::vector<Simulation::SavedWallHistory> Simulation::saved_wall_history() const {
  if (pending_) return pending_walls_;  // as above
  std::vector<SavedWallHistory> out;
  for (std::size_t r = 0; r < wc_.size(); ++r)
    if (wc_.touching[r]) out.push_back({wc_.id[r], wc_.w[r], wc_.hist.get(r)});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.w != b.w ? a.w < b.w : a.a < b.a; });
  return out;
}

void Simulation::restore_history(std::vector<SavedPairHistory> pairs, std::vector<SavedWallHistory> walls) {
  ++revision_;
  pending_pairs_ = std::move(pairs);
  pending_walls_ = std::move(walls);
  pending_ = true;
  need_rebuild_ = true;
  forces_valid_ = true;  // the checkpoint carries the forces of its last step
}

}  // namespace granum::sim
