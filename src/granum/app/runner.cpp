#include "granum/app/runner.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "granum/app/blowup_report.hpp"
#include "granum/app/bond_section.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/json_writer.hpp"
#include "granum/app/particle_insertion.hpp"
#include "granum/app/restart_guard.hpp"
#include "granum/app/run_report.hpp"
#include "granum/core/error.hpp"
#include "granum/io/atomic_file.hpp"
#include "granum/io/checkpoint.hpp"
#include "granum/measure/tracking.hpp"
#include "granum/measure/wall_load.hpp"
#include "granum/protocol/pressure_servo.hpp"

namespace granum::app {

namespace {

volatile std::sig_atomic_t g_signal = 0;

// Only records the signal: any number of SIGINT/SIGTERM (GNU timeout sends a second one) end the
// run the same way, with one complete checkpoint and a final run.json (exit 4).
extern "C" void on_signal(int s) {
  if (!g_signal) g_signal = s;
}

std::string g(double v) { return fmt::format("{:.10g}", v); }

}  // namespace

int pending_signal() { return g_signal; }

void catch_stop_signals() {
  g_signal = 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

Runner::Runner(const CaseConfig& c, BuiltCase b, RunOptions o)
    : c_(c), b_(std::move(b)), o_(std::move(o)), progress_(o_.quiet, c.output.progress_every, o_.progress) {
  if (!o_.stop) o_.stop = [] { return static_cast<int>(g_signal); };
  if (!o_.message) o_.message = [](const std::string& m) { std::fprintf(stderr, "granum: %s\n", m.c_str()); };
  o_.stop_every = std::max<std::int64_t>(1, o_.stop_every);
  st_.dt = b_.dt;
  st_.dt_rayleigh = b_.dt_rayleigh;
  st_.out_dir = std::filesystem::absolute(o_.out).string();
  servo_.resize(b_.sim->walls().size());
  for (std::size_t w = 0; w < servo_.size(); ++w)
    servo_[w] = c_.walls[static_cast<std::size_t>(b_.wall_spec[w])].motion.servo;
  st_.servo_from.assign(servo_.size(), 0);
  st_.servo_t0.assign(servo_.size(), 0);
  st_.track_ids.assign(c_.tracks.size(), {});
  st_.track_picked.assign(c_.tracks.size(), 0);
  tracks_.resize(c_.tracks.size());
  for (const auto& l : c_.lab_tests) labs_.push_back(l->start(b_));
  share_out();  // on several MPI ranks (runner_ranks.cpp)
}

std::string Runner::series_header_all() const {
  std::string h = series_header(*b_.sim);
  for (const auto& l : labs_) h += l->series_header();
  if (c_.bonds) h += bond_series_header();
  for (const auto& x : o_.extra_series) h += "," + x;
  return h;
}

void Runner::set_motion(int w, const MotionSpec& m) {
  sim::Simulation& sim = *b_.sim;
  walls::Wall& wall = sim.walls()[static_cast<std::size_t>(w)];
  wall.motion = m.motion;
  for (auto& t : wall.motion.times) t += sim.time();  // a stage's table counts from the stage start
  if (m.servo) {
    wall.motion.velocity = wall.velocity;
    st_.servo_from[static_cast<std::size_t>(w)] = measure::wall_load(sim, w).normal / m.servo->area;
    st_.servo_t0[static_cast<std::size_t>(w)] = sim.time();
  }
  servo_[static_cast<std::size_t>(w)] = m.servo;
  view_.reset();  // the replica's walls have the old motion
}

std::string Runner::summary() {
  auto x = lab_context();
  std::string s;
  for (const auto& l : labs_) s += l->summary_text(x);
  return s;
}

std::string Runner::missed() const {
  std::string s;
  for (const auto& l : labs_)
    if (auto m = l->missed(); !m.empty()) s += (s.empty() ? "" : "; ") + m;
  return s;
}

void Runner::finish_labs() {
  auto x = lab_context();
  for (const auto& l : labs_) l->finish(x);
}

void Runner::resume(RunnerState s, const std::filesystem::path& from_dir, const std::filesystem::path& checkpoint) {
  s.out_dir = std::filesystem::absolute(o_.out).string();
  ++s.segments;
  st_ = std::move(s);
  resumed_ = true;
  // servo walls of the stages begun so far (their velocities came back with the checkpoint)
  const std::size_t upto = std::min<std::size_t>(st_.stage + (st_.stage_started ? 1 : 0), c_.stages.size());
  for (std::size_t k = 0; k < upto; ++k)
    for (const auto& m : c_.stages[k].walls)
      for (int w : b_.walls.at(m.wall)) servo_[static_cast<std::size_t>(w)] = m.motion.servo;
  std::filesystem::create_directories(o_.out / "checkpoints");
  const std::int64_t step = b_.sim->step_count();
  series_ = CsvLog(o_.out / "series.csv", series_header_all());
  events_ = CsvLog(o_.out / "events.csv", "time [s],step [-],stage,kind,message");
  if (st_.lab_state.size() != labs_.size())
    throw FileFormatError(fmt::format("the checkpoint holds the state of {} lab tests; the case has {}",
                                      st_.lab_state.size(), labs_.size()));
  {
    auto x = lab_context();
    for (std::size_t k = 0; k < labs_.size(); ++k) {
      labs_[k]->decode(st_.lab_state[k]);
      labs_[k]->resume(x);
    }
  }
  {
    // a run from Python with its own series columns, continued without them: refused, not mixed
    std::ifstream in(from_dir / "series.csv");
    std::string old, ours = series_header_all();
    if (in && std::getline(in, old) && old.size() > ours.size() && old.compare(0, ours.size() + 1, ours + ",") == 0)
      throw InputError(fmt::format(
          "{}: series.csv has the columns {} after the engine's, computed in Python (granum.Simulation(series=...)); "
          "this continuation would leave them empty: continue it from Python with "
          "granum.Simulation.restart(CHECKPOINT, series=...) giving the same columns",
          (from_dir / "series.csv").string(), old.substr(ours.size() + 1)));
  }
  series_.adopt(from_dir / "series.csv", step);
  events_.adopt(from_dir / "events.csv", step);
  for (std::size_t k = 0; k < c_.tracks.size() && k < st_.track_picked.size(); ++k)
    if (st_.track_picked[k]) {
      tracks_[k] = CsvLog(o_.out / (c_.tracks[k].name + ".csv"), track_header(st_.track_ids[k]));
      tracks_[k].adopt(from_dir / (c_.tracks[k].name + ".csv"), step);
    }
  const bool same_dir = std::filesystem::equivalent(from_dir, o_.out);
  if (!same_dir) {  // frames of the earlier segment stay in its own folder
    st_.vtk_times.clear();
  }
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(o_.out / "checkpoints", ec)) {
    const std::string n = e.path().filename().string();
    if (const auto k = checkpoint_step(n); k && *k <= step) checkpoints_.push_back(e.path());
  }
  std::sort(checkpoints_.begin(), checkpoints_.end());
  event("restart", fmt::format("continued from {} at step {} (segment {})", checkpoint.string(), step, st_.segments));
}

void Runner::continue_at(std::size_t k, const std::vector<std::string>& old_names) {
  auto x = lab_context();
  for (const auto& l : labs_) l->remap_stages(x, old_names);
  if (k > st_.stage || (k == st_.stage && !st_.stage_started)) return;  // the change is still ahead
  if (st_.stage_started && !st_.stages.empty() && st_.stages.back().step_end < 0) {
    StageRecord& r = st_.stages.back();  // the stage in progress ends here
    r.t_end = b_.sim->time();
    r.step_end = b_.sim->step_count();
    r.end_reason = "continued";
  }
  event("continue", fmt::format("the case was changed (--set {}); continuing from stage {} '{}'",
                                c_.overrides.empty() ? "" : c_.overrides.back(), k + 1,
                                k < c_.stages.size() ? c_.stages[k].name : ""));
  st_.stage = static_cast<std::uint32_t>(k);
  st_.stage_started = false;
}

double Runner::wall_now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void Runner::event(const std::string& kind, const std::string& message) {
  const std::string stage = st_.stage < c_.stages.size() ? c_.stages[st_.stage].name : "";
  events_.add_row(fmt::format("{},{},{},{},{}", g(b_.sim->time()), b_.sim->step_count(), csv_quote(stage), kind,
                              csv_quote(message)));
}

void Runner::warn(const std::string& message) {
  event("warning", message);
  progress_.clear();
  o_.message("warning: " + message);
}

// Bonds add springs that the Rayleigh step does not know: the time step against the packing's
// critical step (sim/critical_step.cpp), in events.csv, and a warning above it. The estimate is
// conservative (a 2,000-primary granule ran at 1.9 times it and blew up at 2.45 times it), so the
// warning is at 1, not at PFC's safety factor of 0.8.
void Runner::check_bonded_step(sim::Simulation& sim) {
  const sim::CriticalStep cs = sim.critical_step();
  if (!std::isfinite(cs.dt)) return;
  const real_t ratio = sim.dt() / cs.dt;
  const std::string what = fmt::format(
      "dt = {:.4g} s is {:.3g} of the bonded packing's critical step {:.4g} s (grain {}: {} contacts and bonds, "
      "{}; {:.3g} per grain on average)",
      sim.dt(), ratio, cs.dt, cs.id, cs.springs, cs.rotational ? "its rotation" : "its translation", cs.mean_springs);
  event("time step", what);
  if (ratio > 1)
    warn(what + "; above it bonded grains may blow up: expected a smaller simulation.dt or dt_rayleigh_fraction");
}

// The granule builds' reports (case_builder.hpp, GranuleCache): events.csv and stderr.
void Runner::record_granule_events() {
  for (const auto& [kind, message] : b_.granules.events) {
    if (kind == "warning") {
      warn(message);
      continue;
    }
    event(kind, message);
    if (!o_.quiet) {
      progress_.clear();
      o_.message(message);
    }
  }
  b_.granules.events.clear();
}

void Runner::begin_stage() {
  sim::Simulation& sim = *b_.sim;
  const StageSpec& s = c_.stages[st_.stage];
  StageRecord r;
  r.name = s.name;
  r.t_start = sim.time();
  r.step_start = sim.step_count();
  st_.stages.push_back(r);
  if (s.remove_above) level(s);
  const std::int64_t added = insert_sources(c_, sim, s.name, b_.granules);
  record_granule_events();
  const std::int64_t bonded = create_stage_bonds(c_.bonds, sim, s.name);  // after the stage's grains
  if (bonded >= 0) {
    event("bonds", fmt::format("created {} parallel bonds", bonded));
    check_bonded_step(sim);
  }
  if (st_.stage == 0) start_pours("");  // pours without a stage begin with the first
  start_pours(s.name);
  for (const auto& m : s.walls)
    for (int w : b_.walls.at(m.wall)) set_motion(w, m.motion);
  if (s.gravity) sim.set_gravity(*s.gravity);
  {
    auto x = lab_context();
    for (const auto& l : labs_) l->begin_stage(x);
  }
  pick_tracks(s.name);
  st_.stage_t0 = sim.time();
  st_.held_since = -1;
  st_.stage_step0 = sim.step_count();
  st_.wall_disp0.clear();
  for (const auto& w : sim.walls()) st_.wall_disp0.push_back(w.displacement);
  st_.stage_started = true;
  stage_wall0_ = wall_now();
  stage_wall_step0_ = sim.step_count();
  std::string end;
  switch (s.end) {
    case EndKind::time:
      end = fmt::format("time = {:g} s", s.value);
      break;
    case EndKind::steps:
      end = fmt::format("steps = {:g}", s.value);
      break;
    case EndKind::kinetic_energy_below:
      end = fmt::format("kinetic energy below {:g} J", s.value);
      break;
    case EndKind::wall_force_above:
      end = fmt::format("force ({}) on wall {} above {:g} N", s.component, s.wall, s.value);
      break;
    case EndKind::wall_pressure_above:
      end = fmt::format("pressure on wall {} above {:g} Pa", s.wall, s.value);
      break;
    case EndKind::wall_displacement:
      end = fmt::format("wall {} moved {:g} m", s.wall, s.value);
      break;
    case EndKind::kinetic_energy_per_grain_below:
      end = fmt::format("kinetic energy per grain below {:g} J", s.value);
      break;
    case EndKind::poured:
      end = "all grains poured";
      break;
    case EndKind::lab_test:
      end = fmt::format("the end condition of [{}] for its {} stage",
                        c_.lab_tests[static_cast<std::size_t>(s.owner)]->section(), s.kind);
      break;
  }
  if (s.poured && s.end != EndKind::poured) end += ", once all grains are poured";
  event("stage_start", fmt::format("stage {} of {}{}: ends at {}{}", st_.stage + 1, c_.stages.size(),
                                   s.kind.empty() ? "" : " (" + s.kind + ")", end,
                                   added ? fmt::format("; inserted {} grains", added) : ""));
}

double Runner::stage_quantity(const StageSpec& s) const {
  const sim::Simulation& sim = *b_.sim;
  if (s.end == EndKind::kinetic_energy_below) return sim.kinetic_energy() + sim.rotational_energy();
  if (s.end == EndKind::kinetic_energy_per_grain_below) {
    const auto n = sim.grain_count();
    return n ? (sim.kinetic_energy() + sim.rotational_energy()) / static_cast<double>(n) : 0;
  }
  if (s.wall.empty()) return 0;
  const int w = b_.walls.at(s.wall).front();
  const walls::Wall& wall = sim.walls()[static_cast<std::size_t>(w)];
  // the compressive normal load N_w = sum f_k . n_k (measure/wall_load.hpp): for a plane it equals
  // -F.n; for a disk it counts the grains on either face as pressing it
  const real_t f_n =
      s.end == EndKind::wall_force_above && s.component != "normal" ? 0 : measure::wall_load(sim, w).normal;
  switch (s.end) {
    case EndKind::wall_force_above:
      if (s.component == "normal") return f_n;
      if (s.component == "magnitude") return norm(wall.force);
      return std::fabs(wall.force[s.component[0] - 'x']);
    case EndKind::wall_pressure_above:
      return f_n / s.area;
    case EndKind::wall_displacement:
      return norm(wall.displacement - st_.wall_disp0[static_cast<std::size_t>(w)]);
    default:
      return 0;
  }
}

std::string Runner::stage_quantity_text(const StageSpec& s) const {
  switch (s.end) {
    case EndKind::kinetic_energy_below:
      return fmt::format("KE {:.3g} J (target < {:.3g})", stage_quantity(s), s.value);
    case EndKind::kinetic_energy_per_grain_below:
      return fmt::format("KE/grain {:.3g} J (target < {:.3g}){}", stage_quantity(s), s.value,
                         all_poured() ? "" : ", pouring");
    case EndKind::poured:
      return all_poured() ? "all poured" : "pouring";
    case EndKind::wall_force_above:
      return fmt::format("F({}) {:.4g} N of {:.4g}", s.wall, stage_quantity(s), s.value);
    case EndKind::wall_pressure_above:
      return fmt::format("p({}) {:.4g} Pa of {:.4g}", s.wall, stage_quantity(s), s.value);
    case EndKind::wall_displacement:
      return fmt::format("u({}) {:.4g} m of {:.4g}", s.wall, stage_quantity(s), s.value);
    case EndKind::lab_test: {
      auto x = const_cast<Runner*>(this)->lab_context();
      return labs_[static_cast<std::size_t>(s.owner)]->stage_progress(x, s);
    }
    default:
      return {};
  }
}

std::string Runner::check_end(const StageSpec& s) {
  const sim::Simulation& sim = *b_.sim;
  const double elapsed = sim.time() - st_.stage_t0;
  const double half = 0.5 * sim.dt();
  const std::int64_t steps = sim.step_count() - st_.stage_step0;
  switch (s.end) {
    case EndKind::time:
      return elapsed >= s.value - half ? "condition" : "";
    case EndKind::steps:
      return static_cast<double>(steps) >= s.value ? "condition" : "";
    default:
      break;
  }
  if (elapsed >= s.min_time - half && (!s.poured || all_poured())) {
    if (s.end == EndKind::poured) return "condition";
    if (s.end == EndKind::lab_test) {
      auto x = lab_context();
      if (labs_[static_cast<std::size_t>(s.owner)]->stage_done(x, s)) return "condition";
    } else if (s.end == EndKind::kinetic_energy_below || s.end == EndKind::kinetic_energy_per_grain_below) {
      // hold_time: a settling sample has quiet moments between its slips; the condition counts only
      // when it has held at every test over hold_time.
      if (steps % s.check_every == 0) {
        if (stage_quantity(s) >= s.value)
          st_.held_since = -1;
        else if (st_.held_since < 0)
          st_.held_since = sim.time();
        if (st_.held_since >= 0 && sim.time() - st_.held_since >= s.hold_time - half) return "condition";
      }
    } else if (stage_quantity(s) >=
               s.value * (1 - 1e-12)) {  // a constant-speed wall lands on its value within rounding
      return "condition";
    }
  }
  if (s.max_time && elapsed >= *s.max_time - half) return "max_time";
  return "";
}

void Runner::end_stage(const std::string& reason) {
  const StageSpec& s = c_.stages[st_.stage];
  StageRecord& r = st_.stages.back();
  r.t_end = b_.sim->time();
  r.step_end = b_.sim->step_count();
  r.end_reason = reason;
  {
    auto x = lab_context();
    for (const auto& l : labs_) l->end_stage(x, reason);
  }
  if (reason == "max_time")
    warn(fmt::format("stage '{}' reached max_time = {:g} s before its end condition ({})", s.name, *s.max_time,
                     stage_quantity_text(s)));
  event("stage_end",
        fmt::format("stage '{}' ended after {:.6g} s, {} steps ({}){}", s.name, r.t_end - r.t_start,
                    r.step_end - r.step_start, reason,
                    s.end == EndKind::time || s.end == EndKind::steps ? "" : "; " + stage_quantity_text(s)));
}

void Runner::apply_servos() {
  sim::Simulation& sim = *b_.sim;
  for (std::size_t k = 0; k < servo_.size(); ++k) {
    if (!servo_[k]) continue;
    const ServoSpec& s = *servo_[k];
    protocol::PressureServoConfig pc;
    pc.wall = static_cast<int>(k);
    pc.area = s.area;
    pc.alpha = s.alpha;
    pc.v_max = s.max_speed;
    pc.accel_time = s.accel_time;
    double target = s.pressure;
    if (s.ramp_time > 0) {
      const double f = std::min(1.0, (sim.time() - st_.servo_t0[k]) / s.ramp_time);
      target = st_.servo_from[k] + f * (s.pressure - st_.servo_from[k]);
    }
    protocol::PressureServo(pc).update(sim, target);
  }
}

void Runner::series_row() {
  const sim::Simulation& sim = *b_.sim;
  if (st_.last_series_step == sim.step_count()) return;
  st_.last_series_step = sim.step_count();
  std::string row = fmt::format("{},{},{},{},{},{},{}", g(sim.time()), sim.step_count(), g(sim.kinetic_energy()),
                                g(sim.rotational_energy()), sim.contact_count(), g(sim.coordination_number()),
                                g(sim.diagnostics().max_overlap_ratio));
  for (const auto& w : sim.walls())
    row += fmt::format(",{},{},{},{},{},{}", g(w.force.x), g(w.force.y), g(w.force.z), g(w.point.x), g(w.point.y),
                       g(w.point.z));
  {
    auto x = lab_context();
    for (const auto& l : labs_) row += l->series_columns(x);
  }
  if (c_.bonds) row += bond_series_columns(sim);
  if (o_.extra_series_row) row += o_.extra_series_row();
  series_.add_row(row);
  track_rows();
  if (o_.on_output) o_.on_output("series", (o_.out / "series.csv").string());
}

void Runner::vtk_frame() {
  if (!vtk_ || st_.last_vtk_step == b_.sim->step_count()) return;
  st_.last_vtk_step = b_.sim->step_count();
  vtk_->write_frame(view());
  st_.vtk_times = vtk_->times();
  if (o_.on_output) o_.on_output("vtk", (o_.out / "vtk").string());
}

void Runner::write_outputs(bool force) {
  const sim::Simulation& sim = *b_.sim;
  const OutputSpec& o = c_.output;
  const double t = sim.time(), half = 0.5 * sim.dt();
  const std::int64_t step = sim.step_count();
  auto due = [&](const std::optional<real_t>& every, const std::optional<std::int64_t>& steps, std::int64_t def,
                 std::int64_t& next) {
    if (force) return true;
    if (every) {
      if (t < static_cast<double>(next) * *every - half) return false;
      next = static_cast<std::int64_t>(std::floor((t + half) / *every)) + 1;
      return true;
    }
    return step % (steps ? *steps : def) == 0;
  };
  if (due(o.series_every, o.series_steps, 100, st_.series_next)) series_row();
  if (o.vtk && due(o.vtk_every, o.vtk_steps, 5000, st_.vtk_next)) vtk_frame();
  if (force || wall_now() - last_flush_ >= 1.0) {
    series_.flush();
    events_.flush();
    for (auto& t : tracks_)
      if (!t.path().empty()) t.flush();
    last_flush_ = wall_now();
  }
}

void Runner::checkpoint(const std::filesystem::path& path) {
  series_.flush();
  events_.flush();
  for (auto& t : tracks_)
    if (!t.path().empty()) t.flush();
  const double before = st_.wall_seconds;
  st_.wall_seconds = before + wall_now();
  ++st_.checkpoints;
  io::CheckpointMeta meta;
  meta.case_path = c_.path;
  meta.case_text = c_.text;
  meta.overrides = c_.overrides;
  meta.seed = c_.simulation.seed;
  st_.lab_state.clear();
  for (const auto& l : labs_) st_.lab_state.push_back(l->encode());
  meta.runner_state = encode(st_);
  meta.inputs = o_.inputs;
  st_.wall_seconds = before;
  io::write_checkpoint(path, view(), meta);
  last_checkpoint_ = path;
  last_ckpt_wall_ = wall_now();
  if (o_.on_output) o_.on_output("checkpoint", path.string());
}

void Runner::periodic_checkpoint() {
  const std::filesystem::path dir = o_.out / "checkpoints";
  const auto path = dir / fmt::format("step_{:012}.ckpt", b_.sim->step_count());
  checkpoint(path);
  checkpoints_.push_back(path);
  while (checkpoints_.size() > static_cast<std::size_t>(c_.output.checkpoint_keep)) {
    std::error_code ec;
    std::filesystem::remove(checkpoints_.front(), ec);
    checkpoints_.erase(checkpoints_.begin());
  }
  write_run_json("running");
}

RunTimings Runner::timings() const {
  RunTimings t;
  t.wall_seconds = st_.wall_seconds + wall_now();
  t.segment_wall_seconds = wall_now();
  t.segment_steps = b_.sim->step_count() - segment_step0_;
  return t;
}

void Runner::write_run_json(const std::string& status, const std::string& message) {
  const RunTimings t = timings();
  // run.json reads the grains: in a decomposed run, those of the replica (its decomposition block
  // comes from the live simulation)
  const sim::DecompositionState dec = b_.sim->decomposition();
  std::unique_ptr<sim::Simulation> live;
  if (decomposed()) {
    view();
    live = std::move(b_.sim);
    b_.sim = std::move(view_);
  }
  struct Restore {
    Runner& r;
    std::unique_ptr<sim::Simulation>& live;
    ~Restore() {
      if (!live) return;
      r.view_ = std::move(r.b_.sim);
      r.b_.sim = std::move(live);
    }
  } restore{*this, live};
  auto x = lab_context();
  auto labs = [&](JsonWriter& j) {
    for (const auto& l : labs_) l->summary_json(j, x);
  };
  io::write_atomically(o_.out / "run.json",
                       run_json(c_, b_, st_, t, status, message, o_.command_line,
                                last_checkpoint_.empty() ? "" : last_checkpoint_.string(), labs, &dec));
}

void Runner::write_final_particles() {
  // %.17g: a later run (or a test) reads back exactly these numbers
  const auto& p = view().particles();
  std::string s = "id,radius,material,x,y,z,vx,vy,vz,wx,wy,wz\n";
  for (index_t k : p.by_id()) {
    const auto i = static_cast<std::size_t>(k);
    s += fmt::format("{},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.id[i],
                     p.radius[i], b_.sim->materials()[p.material[i]].name, p.x[i].x, p.x[i].y, p.x[i].z, p.v[i].x,
                     p.v[i].y, p.v[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z);
  }
  io::write_atomically(o_.out / "particles_final.csv", s);
}

RunOutcome Runner::interrupt(int s) {
  if (!started_ || st_.stage >= c_.stages.size()) throw std::logic_error("Runner::interrupt: the run is not under way");
  progress_.clear();
  event("interrupted", fmt::format("signal {} ({}); checkpoint written", s, s == SIGINT ? "SIGINT" : "SIGTERM"));
  // no extra series row or frame here: the restarted run's outputs must equal an uninterrupted run's
  periodic_checkpoint();
  finish_labs();
  write_run_json("interrupted", fmt::format("stopped by {}; continue with: granum restart {}",
                                            s == SIGINT ? "SIGINT" : "SIGTERM", last_checkpoint_.string()));
  return RunOutcome::interrupted;
}

RunOutcome Runner::run(const std::function<bool()>& pause) {
  sim::Simulation& sim = *b_.sim;
  const bool first = !started_;
  started_ = true;
  if (first) {
    t0_ = std::chrono::steady_clock::now();
    segment_step0_ = sim.step_count();
    std::filesystem::create_directories(o_.out / "checkpoints");
  }
  if (first && !resumed_) {
    series_ = CsvLog(o_.out / "series.csv", series_header_all());
    events_ = CsvLog(o_.out / "events.csv", "time [s],step [-],stage,kind,message");
    event("run_start", fmt::format("case {}, {} stages, dt = {:.4g} s = {:.3g} dt_Rayleigh", c_.path, c_.stages.size(),
                                   st_.dt, st_.dt / st_.dt_rayleigh));
    for (const auto& w : b_.warnings) warn(w);
    record_granule_events();
  }
  if (first && c_.output.vtk) {
    io::VtkOptions vo;
    vo.contacts = c_.output.vtk_contacts;
    vo.binary = c_.output.vtk_binary;
    vtk_ = std::make_unique<io::VtkSeries>(o_.out / "vtk", vo);
    vtk_->set_history(st_.vtk_times);
  }
  try {
    if (first && !resumed_) {
      begin_stage();
      sim.compute_forces();
      if (sim.grain_count() == 0) warn("the case starts with no grains");
      write_outputs(true);
    }
    if (first) write_run_json("running");
    while (st_.stage < c_.stages.size()) {
      if (o_.stop_at_step && sim.step_count() >= *o_.stop_at_step) {  // a replay (commands.cpp, blow-up)
        checkpoint(o_.out / "checkpoints" / "stop.ckpt");
        return RunOutcome::interrupted;
      }
      if (!st_.stage_started) begin_stage();
      apply_servos();
      sim.step();
      run_pours();
      write_outputs(false);
      const std::string reason = check_end(c_.stages[st_.stage]);
      if (!reason.empty()) {
        write_outputs(true);
        end_stage(reason);
        ++st_.stage;
        st_.stage_started = false;
        if (st_.stage < c_.stages.size()) begin_stage();
      }
      const std::int64_t step = sim.step_count();
      const bool by_steps = c_.output.checkpoint_steps && step % *c_.output.checkpoint_steps == 0;
      // on several ranks the clock and the signals are asked every 100 steps, and all ranks agree
      const bool ask = !decomposed() || step % 100 == 0;
      const bool by_clock =
          ask && agreed(c_.output.checkpoint_every && wall_now() - last_ckpt_wall_ >= *c_.output.checkpoint_every);
      if (const int s = ask && step % o_.stop_every == 0 ? agreed(o_.stop()) : 0) return interrupt(s);
      if ((by_steps || by_clock) && st_.stage < c_.stages.size()) periodic_checkpoint();
      report_progress();
      if (pause && st_.stage < c_.stages.size() && pause()) {
        progress_.clear();
        series_.flush();  // the rows so far, for a reader between steps
        events_.flush();
        return RunOutcome::paused;
      }
    }
    progress_.clear();
    write_outputs(true);
    write_final_particles();
    finish_labs();
    const std::string miss = missed();
    event("run_end", fmt::format("{} at t = {:.6g} s, step {}{}", miss.empty() ? "completed" : "incomplete", sim.time(),
                                 sim.step_count(), miss.empty() ? "" : ": " + miss));
    checkpoint(o_.out / "checkpoints" / "final.ckpt");
    series_.flush();
    events_.flush();
    write_run_json(miss.empty() ? "completed" : "incomplete", miss);
    return miss.empty() ? RunOutcome::completed : RunOutcome::incomplete;
  } catch (const BlowUpError& e) {
    progress_.clear();
    // ranked causes (blowup_report.hpp); on several ranks from the rank that met the bad grain,
    // over the replica of all grains
    view_revision_ = -1;  // the step that blew up did not count its revision
    const std::string why = explain_blow_up(agreed_blow_up(e.what()), c_, view(), st_);
    event("blow_up", why);
    // nothing is lost: the lab tests' files hold their rows up to the blow-up
    try {
      finish_labs();
    } catch (const std::exception& f) {
      event("warning", fmt::format("the lab test outputs could not be completed after the blow-up: {}", f.what()));
    }
    series_.flush();
    events_.flush();
    write_run_json("blow_up", why);
    throw BlowUpError(why);
  } catch (const InputError& e) {
    progress_.clear();
    event("error", e.what());
    series_.flush();
    events_.flush();
    write_run_json("input_error", e.what());
    throw;
  }
}

}  // namespace granum::app
