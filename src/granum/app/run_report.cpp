#include "granum/app/run_report.hpp"

#include <omp.h>

#include <ctime>

#include <fmt/format.h>

#include "granum/app/json_writer.hpp"
#include "granum/app/pair_table.hpp"
#include "granum/app/particle_insertion.hpp"
#include "granum/generate/size_distribution.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

std::string series_header(const sim::Simulation& sim) {
  std::string h =
      "time [s],step [-],kinetic_energy [J],rotational_energy [J],contacts [-],coordination [-],max_overlap [-]";
  for (const auto& w : sim.walls())
    for (const char* q : {"fx [N]", "fy [N]", "fz [N]", "x [m]", "y [m]", "z [m]"})
      h += fmt::format(",wall.{}.{}", w.name, q);
  return h;
}

namespace {

void motion_json(JsonWriter& j, const MotionSpec& m) {
  j.begin_object("motion");
  switch (m.motion.kind) {
    case walls::MotionKind::fixed:
      j.value("kind", "fixed");
      break;
    case walls::MotionKind::constant:
      j.value("kind", "constant").vec("velocity", m.motion.velocity.x, m.motion.velocity.y, m.motion.velocity.z);
      break;
    case walls::MotionKind::table:
      j.value("kind", "table").begin_array("times");
      for (double t : m.motion.times) j.value({}, t);
      j.end_array().begin_array("velocities");
      for (const auto& v : m.motion.velocities) j.vec({}, v.x, v.y, v.z);
      j.end_array();
      break;
    case walls::MotionKind::controlled:
      j.value("kind", "servo").value(m.servo->by_force ? "force" : "pressure", m.servo->pressure);
      if (!m.servo->by_force) j.value("area", m.servo->area);
      j.value("alpha", m.servo->alpha).value("max_speed", m.servo->max_speed).value("ramp_time", m.servo->ramp_time);
      break;
  }
  j.end_object();
}

}  // namespace

std::string phase_line(const sim::Simulation& sim, const RunTimings& t) {
  const sim::PhaseTimes& ph = sim.phase_times();
  const double wall = t.segment_wall_seconds;
  if (wall <= 0 || ph.steps == 0) return {};
  const auto pct = [&](double x) { return 100 * x / wall; };
  std::string s = fmt::format("time {:.3g} s: contacts {:.0f} % ({} kernel), walls {:.0f} %", wall, pct(ph.contacts),
                              sim.pair_kernel(), pct(ph.walls));
  if (ph.bonds > 0.005 * wall) s += fmt::format(", bonds {:.0f} %", pct(ph.bonds));
  s += fmt::format(
      ", neighbour lists {:.0f} % ({} rebuilds), integration {:.0f} %, gather {:.0f} %, outputs and protocol {:.0f} %",
      pct(ph.neighbor), ph.rebuilds, pct(ph.integration), pct(ph.gather), pct(std::max(0.0, wall - ph.total())));
  const double n = static_cast<double>(sim.particles().n_owned());
  s += fmt::format("; {:.3g} grain-steps/s", n * static_cast<double>(t.segment_steps) / wall);
  return s;
}

void write_case_json(JsonWriter& j, const CaseConfig& c) {
  j.begin_object("case");
  j.value("path", c.path).value("name", c.name).value("title", c.title);
  j.begin_array("overrides");
  for (const auto& o : c.overrides) j.value({}, o);
  j.end_array();
  const SimulationSpec& s = c.simulation;
  j.begin_object("simulation");
  if (s.dt) j.value("dt", *s.dt);
  if (s.dt_rayleigh_fraction) j.value("dt_rayleigh_fraction", *s.dt_rayleigh_fraction);
  j.vec("gravity", s.gravity.x, s.gravity.y, s.gravity.z).value("skin", s.skin).value("local_damping", s.local_damping);
  j.value("max_overlap", s.max_overlap)
      .value("seed", static_cast<std::int64_t>(s.seed))
      .value("threads", s.threads)
      .end_object();
  if (c.has_domain) {
    j.begin_object("domain")
        .vec("lo", c.domain.lo.x, c.domain.lo.y, c.domain.lo.z)
        .vec("hi", c.domain.hi.x, c.domain.hi.y, c.domain.hi.z);
    j.begin_array("periodic");
    for (bool p : c.domain.periodic) j.value({}, p);
    j.end_array().end_object();
  }
  j.begin_object("contact").value("preset", c.preset).value("normal", contact::to_string(c.law.normal));
  j.value("damping", contact::to_string(c.law.damping)).value("tangential", contact::to_string(c.law.tangential));
  j.value("rolling", contact::to_string(c.law.rolling)).end_object();
  j.begin_array("material");
  for (const auto& ms : c.materials) {
    const auto& m = ms.m;
    j.begin_object()
        .value("name", m.name)
        .value("density", m.density)
        .value("youngs_modulus", m.E)
        .value("poisson_ratio", m.nu);
    j.value("shear_modulus", m.shear_modulus())
        .value("restitution", m.e_n)
        .value("friction", m.mu)
        .value("rolling_friction", m.mu_roll);
    j.value("rigid", m.rigid)
        .value("k_n", m.k_n)
        .value("k_t", m.k_t)
        .value("kappa", m.kappa)
        .value("eta_roll", m.eta_roll)
        .end_object();
  }
  j.end_array().begin_array("material_pair");
  for (const auto& p : c.pairs) {
    j.begin_object().value("a", p.o.a).value("b", p.o.b);
    if (p.o.e_n) j.value("restitution", *p.o.e_n);
    if (p.o.mu) j.value("friction", *p.o.mu);
    if (p.o.mu_roll) j.value("rolling_friction", *p.o.mu_roll);
    if (p.o.k_n) j.value("k_n", *p.o.k_n);
    if (p.o.k_t) j.value("k_t", *p.o.k_t);
    j.end_object();
  }
  j.end_array().begin_array("wall");
  for (const auto& w : c.walls) {
    j.begin_object().value("name", w.name).value("type", w.type).value("material", w.material);
    if (w.type == "box") {
      j.vec("lo", w.lo.x, w.lo.y, w.lo.z).vec("hi", w.hi.x, w.hi.y, w.hi.z).begin_array("open");
      for (const auto& f : w.open) j.value({}, f);
      j.end_array();
    } else if (w.type == "sphere") {
      j.vec("point", w.point.x, w.point.y, w.point.z).value("radius", w.radius);
    } else {
      j.vec("point", w.point.x, w.point.y, w.point.z)
          .vec(w.type == "cylinder" ? "axis" : "normal", w.normal.x, w.normal.y, w.normal.z);
      if (w.type != "plane") j.value("radius", w.radius);
      if (w.type == "cylinder") j.value("length", w.length);
    }
    motion_json(j, w.motion);
    j.end_object();
  }
  j.end_array().begin_array("particles");
  const char* kinds[] = {"file", "dump", "lattice", "random", "granule"};
  for (const auto& p : c.sources) {
    j.begin_object().value("source", kinds[static_cast<int>(p.kind)]).value("stage", p.stage);
    if (!p.path.empty()) j.value("path", p.path);
    if (!p.material.empty()) j.value("material", p.material);
    if (p.kind == SourceKind::lattice)
      j.vec("origin", p.origin.x, p.origin.y, p.origin.z)
          .vec("spacing", p.spacing.x, p.spacing.y, p.spacing.z)
          .vec("counts", p.counts[0], p.counts[1], p.counts[2])
          .value("radius", p.r_min);
    if (p.kind == SourceKind::granule) {
      const auto& g = p.granule;
      j.begin_object("granule").value("diameter", g.diameter).value("porosity", g.porosity);
      j.value("primaries", static_cast<std::int64_t>(g.count)).vec("center", p.center.x, p.center.y, p.center.z);
      if (!p.dist.kind.empty()) j.value("diameter_distribution", p.dist.kind);
      j.value("seed", static_cast<std::int64_t>(g.seed)).value("gap_tolerance", g.gap_tolerance);
      j.value("growth_friction", g.growth_friction).value("overlap_bound", g.overlap_bound);
      j.value("max_steps", g.max_steps).value("strict", g.strict);
      if (!p.save.empty()) j.value("save", p.save);
      j.end_object();
    }
    if (p.kind == SourceKind::random) {
      if (p.cylinder) {
        j.begin_object("cylinder").vec("center", p.cyl_center.x, p.cyl_center.y, 0).value("radius", p.cyl_radius);
        j.value("z_min", p.cyl_center.z).value("z_max", p.cyl_center.z + p.cyl_height).end_object();
      } else {
        j.vec("lo", p.lo.x, p.lo.y, p.lo.z).vec("hi", p.hi.x, p.hi.y, p.hi.z);
      }
      j.vec("radius_range", p.r_min, p.r_max, 0);
      if (p.count)
        j.value("count", p.count);
      else
        j.value("volume", p.volume);
      if (p.mass > 0) j.value("mass", p.mass);
      j.value("pour", p.pour);
      if (p.pour) {
        j.value("batch_every", p.batch_every).begin_object("diameter_distribution").value("kind", p.dist.kind);
        j.value("d_min", p.dist.d_min).value("d_max", p.dist.d_max);
        if (p.dist.kind == "sieve") {
          j.begin_array("sizes");
          for (double v : p.dist.sizes) j.value({}, v);
          j.end_array().begin_array("passing");
          for (double v : p.dist.passing) j.value({}, v);
          j.end_array();
        }
        if (p.dist.kind == "mixture") {
          j.begin_array("fractions");
          for (std::size_t k = 0; k < p.dist.fr_min.size(); ++k)
            j.begin_object()
                .value("d_min", p.dist.fr_min[k])
                .value("d_max", p.dist.fr_max[k])
                .value("mass_share", p.dist.fr_share[k])
                .end_object();
          j.end_array();
        }
        j.end_object();
      }
    }
    j.end_object();
  }
  j.end_array().begin_array("stage");
  for (const auto& s : c.stages) {
    j.begin_object().value("name", s.name).value("kind", s.kind).value("end", to_string(s.end)).value("value", s.value);
    if (!s.wall.empty()) j.value("wall", s.wall);
    if (s.end == EndKind::wall_force_above) j.value("component", s.component);
    if (s.end == EndKind::wall_pressure_above) j.value("area", s.area);
    if (s.end != EndKind::time && s.end != EndKind::steps) j.value("min_time", s.min_time);
    if (s.max_time) j.value("max_time", *s.max_time);
    if (s.end == EndKind::kinetic_energy_below || s.end == EndKind::kinetic_energy_per_grain_below)
      j.value("check_every", s.check_every).value("hold_time", s.hold_time);
    if (s.gravity) j.vec("gravity", s.gravity->x, s.gravity->y, s.gravity->z);
    if (s.poured) j.value("poured", true);
    if (s.remove_above) j.value("remove_above", *s.remove_above).value("remove_by", s.remove_by_top ? "top" : "center");
    j.begin_array("walls");
    for (const auto& m : s.walls) {
      j.begin_object().value("wall", m.wall);
      motion_json(j, m.motion);
      j.end_object();
    }
    j.end_array().end_object();
  }
  j.end_array();
  const OutputSpec& o = c.output;
  j.begin_object("output").value("dir", o.dir);
  if (o.series_every)
    j.value("series_every", *o.series_every);
  else
    j.value("series_steps", o.series_steps.value_or(100));
  j.value("vtk", o.vtk);
  if (o.vtk_every)
    j.value("vtk_every", *o.vtk_every);
  else
    j.value("vtk_steps", o.vtk_steps.value_or(5000));
  j.value("vtk_contacts", o.vtk_contacts).value("vtk_binary", o.vtk_binary);
  if (o.checkpoint_every) j.value("checkpoint_every", *o.checkpoint_every);
  if (o.checkpoint_steps) j.value("checkpoint_steps", *o.checkpoint_steps);
  j.value("checkpoint_keep", o.checkpoint_keep).end_object();
  for (const auto& l : c.lab_tests) l->config_json(j);
  j.begin_array("track");
  for (const auto& t : c.tracks) {
    j.begin_object().value("name", t.name).value("stage", t.stage);
    if (t.nearest)
      j.vec("nearest", t.nearest->x, t.nearest->y, t.nearest->z).value("neighbours", t.neighbours);
    else {
      j.begin_array("ids");
      for (auto id : t.ids) j.value({}, id);
      j.end_array();
    }
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

namespace {

// The pours: requested against drawn and inserted (N, volume, mass, passing at the report sizes).
void pours_json(JsonWriter& j, const CaseConfig& c, const RunnerState& st) {
  j.begin_array("pours");
  for (const auto& p : st.pours) {
    const ParticleSourceSpec& s = c.sources[p.source];
    double density = 0;
    for (const auto& m : c.materials)
      if (m.m.name == s.material) density = m.m.density;
    const auto dist = make_distribution(s.dist);
    const auto drawn = pour_diameters(s, c.simulation.seed, source_stream(p.source));
    double v = 0;
    for (double d : drawn) v += pi / 6 * d * d * d;
    const auto passing = generate::realised_passing(drawn, s.dist.report_sizes);
    j.begin_object().value("particles_block", static_cast<std::int64_t>(p.source + 1)).value("kind", s.dist.kind);
    j.begin_object("requested");
    if (s.count > 0)
      j.value("count", s.count);
    else
      j.value("volume", s.volume).value("mass", s.volume * density);
    j.value("expected_count", s.count > 0 ? static_cast<double>(s.count) : s.volume / (pi / 6 * dist.mean_d3()));
    j.end_object()
        .begin_object("realised")
        .value("count", static_cast<std::int64_t>(drawn.size()))
        .value("volume", v)
        .value("mass", v * density);
    j.value("inserted", p.inserted).value("remaining", static_cast<std::int64_t>(p.remaining.size())).end_object();
    j.begin_array("passing");
    for (std::size_t k = 0; k < passing.size(); ++k)
      j.begin_object()
          .value("size", s.dist.report_sizes[k])
          .value("requested", dist.passing_mass(s.dist.report_sizes[k]))
          .value("realised", passing[k])
          .end_object();
    j.end_array().end_object();
  }
  j.end_array();
}

}  // namespace

std::string run_json(const CaseConfig& c, const BuiltCase& b, const RunnerState& st, const RunTimings& t,
                     const std::string& status, const std::string& message, const std::string& command_line,
                     const std::string& last_checkpoint, const std::function<void(JsonWriter&)>& lab_results,
                     const sim::DecompositionState* decomposition) {
  const sim::Simulation& sim = *b.sim;
  JsonWriter j;
  j.begin_object();
  j.value("granum_version", GRANUM_VERSION).value("status", status);
  if (!message.empty()) j.value("message", message);
  j.value("command_line", command_line).value("title", c.title);
  j.begin_array("lab_tests");
  for (const auto& l : c.lab_tests) j.value({}, l->section());
  j.end_array();
  const std::time_t now = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  j.value("written_at", buf);
  write_case_json(j, c);
  real_t mass = 0;
  for (std::size_t k = 0; k < sim.particles().n_owned(); ++k) mass += sim.particles().mass[k];
  j.begin_object("derived");
  j.value("particles", static_cast<std::int64_t>(sim.particles().n_owned())).value("total_mass", mass);
  j.value("rayleigh_step", st.dt_rayleigh).value("dt", st.dt).value("dt_over_rayleigh", st.dt / st.dt_rayleigh);
  j.begin_array("walls");
  for (const auto& w : sim.walls()) j.value({}, w.name);
  j.end_array();
  pair_table_json(j, pair_table(c, sim));  // effective pair values, docs/output.md
  j.begin_array("granules");               // the builds of the granule sources (generate/granule.hpp)
  for (const auto& [k, g] : b.granules.built) {
    j.begin_object().value("source", static_cast<std::int64_t>(k + 1));
    j.value("primaries", static_cast<std::int64_t>(g.x.size())).value("diameter", g.spec.diameter);
    j.value("porosity", g.porosity).value("porosity_target", g.spec.porosity);
    j.value("porosity_lens_corrected", g.porosity_lens_corrected).value("coordination", g.coordination);
    j.value("contacts", g.contacts).value("bond_pairs", g.bond_pairs).value("bond_coordination", g.bond_coordination);
    j.value("isolated", g.isolated).value("mean_overlap", g.mean_overlap).value("max_overlap", g.max_overlap);
    j.value("jams", g.jams).value("final_friction", g.final_friction).value("steps", g.steps);
    j.value("build_seconds", g.wall_time).end_object();
  }
  j.end_array();
  j.end_object();
  j.begin_object("timings").value("wall_seconds", t.wall_seconds).value("segment_wall_seconds", t.segment_wall_seconds);
  j.value("segment_steps", t.segment_steps)
      .value("steps_per_second", t.segment_wall_seconds > 0 ? t.segment_steps / t.segment_wall_seconds : 0.0);
  j.value("segments", st.segments);
  {
    const sim::PhaseTimes& ph = sim.phase_times();
    j.begin_object("phases");  // docs/output.md: wall-clock seconds of this process per phase
    j.value("contacts", ph.contacts).value("walls", ph.walls).value("bonds", ph.bonds);
    j.value("neighbor", ph.neighbor).value("integration", ph.integration).value("gather", ph.gather);
    j.value("outside_engine", std::max(0.0, t.segment_wall_seconds - ph.total()));
    j.value("steps", ph.steps).value("rebuilds", ph.rebuilds).value("pair_kernel", sim.pair_kernel());
    const double n = static_cast<double>(sim.particles().n_owned());
    j.value("grain_steps_per_second",
            t.segment_wall_seconds > 0 ? n * static_cast<double>(t.segment_steps) / t.segment_wall_seconds : 0.0);
    j.end_object();
  }
  j.end_object();
  {
    // docs/parallel.md: the ranks, the threads of each, the slabs (the cuts between ranks along the
    // axis [m]) and the imbalance (largest rank cost over the mean) at the last rebuild
    const sim::DecompositionState d = decomposition ? *decomposition : sim::DecompositionState{};
    j.begin_object("parallel").value("ranks", static_cast<std::int64_t>(d.ranks));
    j.value("threads_per_rank", static_cast<std::int64_t>(omp_get_max_threads()));
    if (d.ranks > 1) {
      j.value("axis", std::string(1, "xyz"[d.slabs.axis])).begin_array("cuts");
      for (std::size_t k = 1; k + 1 < d.slabs.cut.size(); ++k) j.value({}, d.slabs.cut[k]);
      j.end_array();
      j.value("imbalance", d.imbalance).value("rebalances", d.rebalances).value("halo_width", d.halo_width);
      j.value("ghosts_rank0", d.ghosts);
    }
    j.end_object();
  }
  j.begin_object("summary").value("time", sim.time()).value("steps", sim.step_count());
  j.value("kinetic_energy", sim.kinetic_energy()).value("rotational_energy", sim.rotational_energy());
  j.value("contacts", sim.contact_count())
      .value("coordination", sim.coordination_number())
      .value("checkpoints", st.checkpoints);
  if (!last_checkpoint.empty()) j.value("last_checkpoint", last_checkpoint);
  j.begin_array("stages");
  for (const auto& r : st.stages) {
    j.begin_object().value("name", r.name).value("t_start", r.t_start).value("step_start", r.step_start);
    if (r.step_end >= 0) j.value("t_end", r.t_end).value("step_end", r.step_end).value("end_reason", r.end_reason);
    j.end_object();
  }
  j.end_array().begin_array("walls");
  for (const auto& w : sim.walls())
    j.begin_object()
        .value("name", w.name)
        .vec("force", w.force.x, w.force.y, w.force.z)
        .vec("point", w.point.x, w.point.y, w.point.z)
        .vec("displacement", w.displacement.x, w.displacement.y, w.displacement.z)
        .end_object();
  j.end_array().end_object();
  j.begin_object("grains").value("now", static_cast<std::int64_t>(sim.particles().n_owned()));
  std::int64_t inserted = 0;
  for (const auto& p : st.pours) inserted += p.inserted;
  j.value("poured", inserted)
      .value("removed", st.removed)
      .value("removed_volume", st.removed_volume)
      .value("removed_mass", st.removed_mass);
  j.end_object();
  pours_json(j, c, st);
  if (lab_results) lab_results(j);
  j.begin_array("tracked");
  for (std::size_t k = 0; k < c.tracks.size() && k < st.track_ids.size(); ++k) {
    j.begin_object().value("name", c.tracks[k].name).value("file", c.tracks[k].name + ".csv").begin_array("ids");
    for (auto id : st.track_ids[k]) j.value({}, id);
    j.end_array().end_object();
  }
  j.end_array();
  j.end_object();
  return j.str();
}

}  // namespace granum::app
