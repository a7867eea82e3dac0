// granum._core.Runner: a run of a case through the program's own Runner (app/runner.hpp), so a run
// from Python writes the same files as `granum run`, bitwise. The GIL is released while the engine
// steps; every `poll_every` steps the stop test takes it back to serve Python's signal handlers
// (PyErr_CheckSignals: Ctrl-C, Jupyter's interrupt), and the progress sink takes it to call the
// Python callable. Arrays are copies in id order, in SI units.
#include <omp.h>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <limits>
#include <memory>
#include <optional>
#include <thread>
#include <utility>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "granum/app/blowup_report.hpp"
#include "granum/app/case_builder.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/commands.hpp"
#include "granum/app/restart.hpp"
#include "granum/app/restart_guard.hpp"
#include "granum/app/runner.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/app/unit_sanity.hpp"
#include "granum/core/error.hpp"
#include "granum/io/checkpoint.hpp"

namespace granum::python {

namespace {

namespace fs = std::filesystem;

const char* outcome_name(app::RunOutcome r) {
  switch (r) {
    case app::RunOutcome::completed:
      return "completed";
    case app::RunOutcome::interrupted:
      return "interrupted";
    case app::RunOutcome::incomplete:
      return "incomplete";
    case app::RunOutcome::paused:
      return "paused";
  }
  return "?";
}

py::array_t<double> vec3_array(const std::vector<Vec3>& v, const std::vector<index_t>& order) {
  py::array_t<double> a({static_cast<py::ssize_t>(order.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Vec3& x = v[static_cast<std::size_t>(order[k])];
    w(k, 0) = x.x;
    w(k, 1) = x.y;
    w(k, 2) = x.z;
  }
  return a;
}

template <class T, class U>
py::array_t<T> scalar_array(const std::vector<U>& v, const std::vector<index_t>& order) {
  py::array_t<T> a(static_cast<py::ssize_t>(order.size()));
  auto w = a.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < order.size(); ++k) w(k) = static_cast<T>(v[static_cast<std::size_t>(order[k])]);
  return a;
}

}  // namespace

class Runner {
 public:
  Runner(const Case& pc, const std::string& out, int threads, std::int64_t poll_every, std::vector<std::string> series,
         py::object series_row)
      : c_(std::make_unique<app::CaseConfig>(pc.c)), series_row_(std::move(series_row)) {
    if (threads > 0) c_->simulation.threads = threads;
    if (c_->simulation.threads > 0) omp_set_num_threads(c_->simulation.threads);
    fs::path dir = out;
    if (dir.empty()) dir = !c_->output.dir.empty() ? fs::path(c_->output.dir) : fs::path("runs") / c_->name;
    app::BuiltCase b;
    {
      py::gil_scoped_release nogil;
      b = app::build_case(*c_);
    }
    app::remove_stale_temporaries(dir);  // a killed run's NAME.tmpPID files
    app::RunOptions o = options(dir, poll_every, std::move(series));
    o.inputs = app::case_inputs(*c_);
    warnings_ = b.warnings;
    r_ = std::make_unique<app::Runner>(*c_, std::move(b), o);
  }

  // `granum restart CHECKPOINT [--out DIR] [--accept-changed] [--set ...]` (app/restart.hpp): the
  // case text and overrides stored in the checkpoint plus `sets`, its folder's outputs taken up to
  // its step, the run continued bitwise (or from the first stage `sets` changed).
  static std::unique_ptr<Runner> restart(const std::string& checkpoint, const std::string& out, int threads,
                                         std::int64_t poll_every, bool accept_changed, std::vector<std::string> sets,
                                         std::vector<std::string> series, py::object series_row) {
    app::RestartRequest q;
    q.checkpoint = checkpoint;
    q.out = out;
    q.sets = std::move(sets);
    q.threads = threads;
    q.accept_changed = accept_changed;
    q.accept_hint = "accept_changed=True";
    q.out_hint = "out=NEW_DIR";
    app::PreparedRestart p = app::prepare_restart(q);
    auto self = std::unique_ptr<Runner>(new Runner());
    self->series_row_ = std::move(series_row);
    self->c_ = std::make_unique<app::CaseConfig>(p.config);  // p.config stays for resume_restart
    app::RunOptions o = self->options(p.out, poll_every, std::move(series));
    o.inputs = p.inputs;
    self->resumed_from_ = p.checkpoint;
    self->r_ = std::make_unique<app::Runner>(*self->c_, std::move(p.built), o);
    for (const auto& m : p.changed) self->message("warning: accept_changed: " + m);
    app::resume_restart(*self->r_, p, q);
    return self;
  }

  Case case_config() const { return Case{*c_}; }

  // Zero-copy, read-only arrays over the engine's own memory, in slot order (with "id" to map
  // them), for the owned grains. While any of them is alive the run refuses to advance: the engine
  // moves, reorders and reallocates that memory at every step and neighbour rebuild.
  static py::dict view(py::object self_obj) {
    Runner& self = self_obj.cast<Runner&>();
    if (self.running_)  // a view kept by a callback would see the engine move under it
      throw std::runtime_error("view() is refused while the run steps (in a callback): take copies, particles()");
    const auto& p = self.ready().sim().particles();
    const auto n = static_cast<py::ssize_t>(p.n_owned());
    struct Guard {
      std::shared_ptr<int> alive;
      py::object owner;  // keeps the Runner (and its memory) alive as long as a view is
    };
    ++*self.views_;
    auto* g = new Guard{self.views_, self_obj};
    py::capsule base(g, [](void* q) {
      auto* gg = static_cast<Guard*>(q);
      --*gg->alive;
      delete gg;
    });
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles for a view");
    auto make = [&](const double* data, bool vec) {
      py::array a = vec ? py::array(py::dtype::of<double>(), {n, py::ssize_t{3}}, {}, data, base)
                        : py::array(py::dtype::of<double>(), {n}, {}, data, base);
      a.attr("flags").attr("writeable") = false;
      return a;
    };
    py::dict d;
    py::array id(py::dtype::of<std::int64_t>(), {n}, {}, p.id.data(), base);
    id.attr("flags").attr("writeable") = false;
    d["id"] = id;
    d["radius"] = make(p.radius.data(), false);
    d["mass"] = make(p.mass.data(), false);
    d["x"] = make(&p.x.data()->x, true);
    d["v"] = make(&p.v.data()->x, true);
    d["omega"] = make(&p.omega.data()->x, true);
    d["force"] = make(&p.force.data()->x, true);
    d["torque"] = make(&p.torque.data()->x, true);
    return d;
  }

  int views_alive() const { return *views_; }

  // Runs until the end, or until `steps` more steps, or until stage index `until_stage` has ended,
  // or (stage_change) until the stage changes; returns the outcome's name.
  std::string advance(std::optional<std::int64_t> steps, std::optional<std::size_t> until_stage, bool stage_change,
                      py::object progress, py::object message, py::object output) {
    if (done_) throw std::runtime_error(fmt::format("the run has ended ({}); start a new Simulation", done_name_));
    if (running_)
      throw std::runtime_error(
          "the run is already stepping: run() and step() cannot be called from its callbacks or another thread");
    if (*views_ > 0)
      throw std::runtime_error(fmt::format(
          "{} view(s) of the particles (Simulation.view()) are alive: the run cannot advance while they point into "
          "the engine's memory; delete them (del v) or leave their `with` block, or use the copies of particles()",
          *views_));
    progress_cb_ = std::move(progress);
    message_cb_ = std::move(message);
    output_cb_ = std::move(output);
    error_.reset();
    const sim::Simulation& sim = r_->sim();
    const std::optional<std::int64_t> target =
        steps ? std::optional<std::int64_t>(sim.step_count() + *steps) : std::nullopt;
    const std::size_t stage0 = r_->state().stage;
    auto pause = [&] {
      if (error_) return true;
      if (target && sim.step_count() >= *target) return true;
      if (until_stage && r_->state().stage > *until_stage) return true;
      return stage_change && r_->state().stage != stage0;
    };
    app::RunOutcome res;
    running_ = std::this_thread::get_id();
    try {
      py::gil_scoped_release nogil;
      res = r_->run(pause);
    } catch (const BlowUpError& e) {  // run.json says so; blowup/ keeps it, as `granum run` does
      running_.reset();
      done_ = true;
      done_name_ = "failed";
      std::string kept;
      {
        py::gil_scoped_release nogil;  // the replay of the last good step takes a while
        try {
          kept = app::keep_blow_up(*r_, *c_, resumed_from_);
        } catch (const std::exception& k) {
          kept = fmt::format("the blown-up state could not be kept: {}", k.what());
        }
      }
      throw BlowUpError(app::with_unit_note(e.what(), warnings_) + "\n  " + kept);
    } catch (...) {  // an error at run time: run.json says so, the run is over
      running_.reset();
      done_ = true;
      done_name_ = "failed";
      throw;
    }
    running_.reset();
    progress_cb_ = py::none();
    message_cb_ = py::none();
    output_cb_ = py::none();
    if (error_) {  // a callback raised
      auto e = std::move(*error_);
      error_.reset();
      throw e;
    }
    if (res != app::RunOutcome::paused) {
      done_ = true;
      done_name_ = outcome_name(res);
    }
    return outcome_name(res);
  }

  // Ctrl-C that came while Python ran between two advance() calls: the checkpoint of a stop.
  bool interrupt() {
    if (done_ || !ready().under_way()) return false;
    py::gil_scoped_release nogil;
    ready().interrupt(SIGINT);
    done_ = true;
    done_name_ = "interrupted";
    return true;
  }

  // Setters between steps (granum.Simulation.set_positions, ...): `what` is x [m], v [m/s] or
  // omega [rad/s] of the grains `ids`, one row [x, y, z] per id. Every id and value is checked
  // before anything changes. New positions mark the neighbour list stale, so the next step
  // rebuilds it; the forces of the old positions still act in the next step's first half kick.
  void set_vectors(const std::string& what, const py::array_t<std::int64_t, py::array::forcecast>& ids,
                   const py::array_t<double, py::array::forcecast>& values) {
    if (done_) throw std::runtime_error(fmt::format("the run has ended ({}); start a new Simulation", done_name_));
    if (running_)
      throw std::runtime_error("set_* is refused while the run steps (in a callback): change grains between steps");
    if (what != "positions" && what != "velocities" && what != "angular_velocities")
      throw std::invalid_argument(
          fmt::format("set_vectors: '{}': expected positions, velocities or angular_velocities", what));
    if (ids.ndim() != 1 || values.ndim() != 2 || values.shape(1) != 3 || values.shape(0) != ids.shape(0))
      throw std::invalid_argument(
          fmt::format("set_{}: expected ids of shape (n,) and values of shape (n, 3); got {} "
                      "ids and values of {} dimension(s)",
                      what, ids.size(), values.ndim()));
    sim::Simulation& s = ready().sim_for_update();
    auto& p = s.particles();
    const auto id = ids.unchecked<1>();
    const auto v = values.unchecked<2>();
    std::vector<index_t> slots;
    for (py::ssize_t k = 0; k < id.shape(0); ++k) {
      const index_t slot = p.slot_of(id(k));
      if (slot < 0) throw std::invalid_argument(fmt::format("set_{}: no grain has id {}", what, id(k)));
      for (py::ssize_t c = 0; c < 3; ++c)
        if (!std::isfinite(v(k, c)))
          throw std::invalid_argument(fmt::format("set_{}: value {} of grain {} is not finite", what, v(k, c), id(k)));
      slots.push_back(slot);
    }
    for (std::size_t k = 0; k < slots.size(); ++k) {
      const auto r = static_cast<py::ssize_t>(k);
      const Vec3 x{v(r, 0), v(r, 1), v(r, 2)};
      const auto slot = static_cast<std::size_t>(slots[k]);
      if (what == "positions")
        p.x[slot] = x;
      else if (what == "velocities")
        p.v[slot] = x;
      else  // angular_velocities
        p.omega[slot] = x;
    }
    if (what == "positions") s.invalidate_neighbors();
  }

  // A checkpoint now, between steps (granum.Simulation.checkpoint): its path.
  std::string checkpoint_now() {
    if (done_)
      throw std::runtime_error(fmt::format("the run has ended ({}); its last checkpoint is final.ckpt", done_name_));
    if (running_) throw std::runtime_error("checkpoint() is refused while the run steps (in a callback)");
    if (!ready().under_way())
      throw std::runtime_error("checkpoint(): the run has not started yet; step() or run() first");
    py::gil_scoped_release nogil;
    return ready().checkpoint_now().string();
  }

  py::dict particles() const {
    const auto& p = ready().sim().particles();
    const auto& order = p.by_id();
    py::dict d;
    d["id"] = scalar_array<std::int64_t>(p.id, order);
    d["radius"] = scalar_array<double>(p.radius, order);
    d["mass"] = scalar_array<double>(p.mass, order);
    d["material"] = scalar_array<std::int32_t>(p.material, order);
    d["x"] = vec3_array(p.x, order);
    d["v"] = vec3_array(p.v, order);
    d["omega"] = vec3_array(p.omega, order);
    d["force"] = vec3_array(p.force, order);
    d["torque"] = vec3_array(p.torque, order);
    d["contacts"] = scalar_array<std::int32_t>(p.contacts, order);
    return d;
  }

  py::dict walls() const {
    const auto& w = ready().sim().walls();
    std::vector<index_t> order(w.size());
    std::vector<Vec3> point, normal, vel, disp, force, torque;
    std::vector<int> contacts;
    std::vector<std::string> names;
    for (std::size_t k = 0; k < w.size(); ++k) {
      order[k] = static_cast<index_t>(k);
      names.push_back(w[k].name);
      point.push_back(w[k].point);
      normal.push_back(w[k].normal);
      vel.push_back(w[k].velocity);
      disp.push_back(w[k].displacement);
      force.push_back(w[k].force);
      torque.push_back(w[k].torque);
      contacts.push_back(w[k].contacts);
    }
    py::dict d;
    d["name"] = names;
    d["point"] = vec3_array(point, order);
    d["normal"] = vec3_array(normal, order);
    d["velocity"] = vec3_array(vel, order);
    d["displacement"] = vec3_array(disp, order);
    d["force"] = vec3_array(force, order);
    d["torque"] = vec3_array(torque, order);
    d["contacts"] = scalar_array<std::int32_t>(contacts, order);
    return d;
  }

  py::dict contacts() const {
    const auto& pc = ready().sim().pair_contacts();
    const auto& ids = ready().sim().particles().id;
    std::vector<std::int64_t> id_i(pc.size()), id_j(pc.size());
    std::vector<index_t> rows;
    const std::vector<index_t> row_i = pc.first_grains();
    for (std::size_t k = 0; k < pc.size(); ++k) {
      if (!pc.touching[k]) continue;
      id_i[k] = ids[static_cast<std::size_t>(row_i[k])];
      id_j[k] = ids[static_cast<std::size_t>(pc.j[k])];
      rows.push_back(static_cast<index_t>(k));
    }
    std::sort(rows.begin(), rows.end(), [&](index_t a, index_t b) {
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      return std::pair(id_i[ua], id_j[ua]) < std::pair(id_i[ub], id_j[ub]);
    });
    py::dict d;
    d["id_i"] = scalar_array<std::int64_t>(id_i, rows);
    d["id_j"] = scalar_array<std::int64_t>(id_j, rows);
    std::vector<double> overlap(pc.size(), 0);
    for (index_t r : rows)
      overlap[static_cast<std::size_t>(r)] = ready().sim().pair_overlap(static_cast<std::size_t>(r));
    d["overlap"] = scalar_array<double>(overlap, rows);
    d["force"] = vec3_array(pc.f, rows);
    return d;
  }

  py::dict wall_contacts() const {
    const auto& wc = ready().sim().wall_contacts();
    std::vector<index_t> rows;
    for (std::size_t k = 0; k < wc.size(); ++k)
      if (wc.touching[k]) rows.push_back(static_cast<index_t>(k));
    std::sort(rows.begin(), rows.end(), [&](index_t a, index_t b) {
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      return std::pair(wc.w[ua], wc.id[ua]) < std::pair(wc.w[ub], wc.id[ub]);
    });
    py::dict d;
    d["id"] = scalar_array<std::int64_t>(wc.id, rows);
    d["wall"] = scalar_array<std::int32_t>(wc.w, rows);
    d["overlap"] = scalar_array<double>(wc.overlap, rows);
    d["force"] = vec3_array(wc.f, rows);
    d["point"] = vec3_array(wc.x_c, rows);
    return d;
  }

  std::vector<std::string> material_names() const {
    std::vector<std::string> v;
    const auto& mt = ready().sim().materials();
    for (int k = 0; k < mt.size(); ++k) v.push_back(mt[k].name);
    return v;
  }

  double time() const { return ready().sim().time(); }
  std::int64_t step() const { return ready().sim().step_count(); }
  double dt() const { return ready().sim().dt(); }
  std::size_t stage() const { return ready().state().stage; }
  std::string out() const { return ready().state().out_dir; }
  std::string last_checkpoint() const { return ready().last_checkpoint().string(); }
  std::string summary() { return ready().summary(); }
  std::string missed() const { return ready().missed(); }
  bool done() const { return done_; }

 private:
  Runner() = default;

  // The runner for a look at its state: refused from another thread while the engine steps (the
  // state changes under it); its own callbacks run between steps and may look.
  const app::Runner& ready() const {
    if (running_ && *running_ != std::this_thread::get_id())
      throw std::runtime_error("the run is stepping in another thread; look at its state between steps");
    return *r_;
  }
  app::Runner& ready() {
    static_cast<const Runner*>(this)->ready();
    return *r_;
  }

  app::RunOptions options(const fs::path& dir, std::int64_t poll_every, std::vector<std::string> series) {
    app::RunOptions o;
    if (!series.empty()) {
      o.extra_series = std::move(series);
      o.extra_series_row = [this, n = o.extra_series.size()] { return series_values(n); };
    }
    o.out = dir;
    o.command_line = "python: granum.Simulation(" + c_->path + ")";
    o.stop_every = std::max<std::int64_t>(1, poll_every);
    o.stop = [this] { return stop_test(); };
    o.progress = [this](const app::ProgressInfo& p) { progress(p); };
    o.message = [this](const std::string& m) { message(m); };
    o.on_output = [this](const std::string& kind, const std::string& path) { output(kind, path); };
    return o;
  }

  // With the GIL: Python's signal handlers run here; KeyboardInterrupt (or any exception they
  // raise) stops the run with a checkpoint, as SIGINT does `granum run`.
  int stop_test() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();  // the Python layer raises KeyboardInterrupt naming the checkpoint
      return SIGINT;
    }
    return 0;
  }

  void progress(const app::ProgressInfo& p) {
    py::gil_scoped_acquire gil;
    if (progress_cb_.is_none() || error_) return;
    try {
      py::dict d;
      d["stage"] = p.stage;
      d["fraction"] = p.fraction;
      d["time"] = p.time;
      d["step"] = p.step;
      d["steps_per_second"] = p.steps_per_second;
      d["eta_seconds"] = p.eta_seconds;
      d["quantity"] = p.quantity;
      progress_cb_(d);
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
    }
  }

  // The values of the Python series columns for one series.csv row, with the GIL; a callable that
  // raises ends the stretch of steps (its row holds nan) and advance() raises its error.
  std::string series_values(std::size_t n) {
    py::gil_scoped_acquire gil;
    std::string row;
    std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
    if (!error_) try {
        const auto got = series_row_().cast<std::vector<double>>();
        if (got.size() != n) throw py::value_error(fmt::format("series: {} values for {} columns", got.size(), n));
        v = got;
      } catch (py::error_already_set& e) {
        error_ = std::move(e);
      } catch (const std::exception& e) {
        PyErr_SetString(PyExc_ValueError, fmt::format("series: {}", e.what()).c_str());
        error_ = py::error_already_set();
      }
    for (double x : v) row += fmt::format(",{:.10g}", x);
    return row;
  }

  // An output was written (app::RunOptions::on_output): Python's on_output / on_checkpoint, with
  // the GIL; a callable that raises ends the stretch of steps and advance() raises its error.
  void output(const std::string& kind, const std::string& path) {
    py::gil_scoped_acquire gil;
    if (output_cb_.is_none() || error_) return;
    try {
      output_cb_(kind, path);
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
    }
  }

  void message(const std::string& m) {
    py::gil_scoped_acquire gil;
    if (message_cb_.is_none() || error_) return;
    try {
      message_cb_(m);
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
    }
  }

  std::unique_ptr<app::CaseConfig> c_;  // the Runner refers to it
  std::vector<std::string> warnings_;   // the build's, repeated by a blow-up they may explain (unit_sanity.hpp)
  fs::path resumed_from_;               // the checkpoint a restart continued from (a blow-up replay starts there)
  std::unique_ptr<app::Runner> r_;
  py::object progress_cb_ = py::none(), message_cb_ = py::none(), output_cb_ = py::none(), series_row_ = py::none();
  std::optional<py::error_already_set> error_;
  bool done_ = false;
  std::string done_name_;
  std::shared_ptr<int> views_ = std::make_shared<int>(0);  // views alive (view())
  std::optional<std::thread::id> running_;                 // the thread in advance(), while it steps
};

void bind_simulation(py::module_& m) {
  py::class_<Runner>(m, "Runner")
      .def(py::init<const Case&, const std::string&, int, std::int64_t, std::vector<std::string>, py::object>(),
           py::arg("case"), py::arg("out"), py::arg("threads"), py::arg("poll_every"), py::arg("series"),
           py::arg("series_row"))
      .def_static("restart", &Runner::restart, py::arg("checkpoint"), py::arg("out"), py::arg("threads"),
                  py::arg("poll_every"), py::arg("accept_changed"), py::arg("sets"), py::arg("series"),
                  py::arg("series_row"))
      .def("case", &Runner::case_config)
      .def("advance", &Runner::advance, py::arg("steps"), py::arg("until_stage"), py::arg("stage_change"),
           py::arg("progress"), py::arg("message"), py::arg("output") = py::none())
      .def("interrupt", &Runner::interrupt)
      .def("set_vectors", &Runner::set_vectors, py::arg("what"), py::arg("ids"), py::arg("values"))
      .def("checkpoint", &Runner::checkpoint_now)
      .def("view", &Runner::view)
      .def_property_readonly("views_alive", &Runner::views_alive)
      .def("particles", &Runner::particles)
      .def("walls", &Runner::walls)
      .def("contacts", &Runner::contacts)
      .def("wall_contacts", &Runner::wall_contacts)
      .def("material_names", &Runner::material_names)
      .def("summary", &Runner::summary)
      .def("missed", &Runner::missed)
      .def_property_readonly("time", &Runner::time)
      .def_property_readonly("step", &Runner::step)
      .def_property_readonly("dt", &Runner::dt)
      .def_property_readonly("stage", &Runner::stage)
      .def_property_readonly("out", &Runner::out)
      .def_property_readonly("last_checkpoint", &Runner::last_checkpoint)
      .def_property_readonly("done", &Runner::done);
}

}  // namespace granum::python
