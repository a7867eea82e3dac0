#include "granum/calibrate/calibrate.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "granum/app/case_parser.hpp"
#include "granum/app/commands.hpp"
#include "granum/calibrate/calibration_file.hpp"
#include "granum/calibrate/journal.hpp"
#include "granum/calibrate/json_path.hpp"
#include "granum/calibrate/measured_curve.hpp"
#include "granum/calibrate/objective.hpp"
#include "granum/calibrate/optimiser.hpp"
#include "granum/calibrate/report.hpp"
#include "granum/calibrate/workers.hpp"
#include "granum/core/error.hpp"

namespace granum::calibrate {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tail(const std::string& s, std::size_t lines) {
  std::size_t pos = s.size();
  for (std::size_t n = 0; n <= lines && pos > 0; ++n) {
    const auto p = s.rfind('\n', pos - 1);
    if (p == std::string::npos) return s;
    pos = p;
  }
  return s.substr(pos + 1);
}

std::string exit_meaning(int code) {
  switch (code) {
    case 1:
      return "a runtime error";
    case 2:
      return "bad input";
    case 3:
      return "a blow-up";
    case 4:
      return "interrupted";
    case 5:
      return "incomplete";
    case 124:
      return "timed out";
    case 127:
      return "could not start";
    default:
      return code > 128 ? fmt::format("killed by signal {}", code - 128) : "an error";
  }
}

class Calibration {
 public:
  Calibration(const CalibrationConfig& c, const Target& t, const fs::path& out, Journal& j, int workers, bool quiet)
      : c_(c),
        t_(t),
        out_(out),
        journal_(j),
        slots_(workers),
        workers_(workers),
        quiet_(quiet),
        exe_(self_executable()),
        t0_(std::chrono::steady_clock::now()) {}

  std::vector<std::string> sets_for(const std::vector<double>& u) const {
    std::vector<std::string> s = c_.sets;
    for (std::size_t i = 0; i < c_.parameters.size(); ++i)
      s.push_back(fmt::format("{}={:.17g}", c_.parameters[i].key, c_.parameters[i].value(u[i])));
    return s;
  }

  bool over_budget() const {
    return g_stop || (c_.optimiser.max_wall_time > 0 && seconds() > c_.optimiser.max_wall_time);
  }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

  // Evaluation `index` at u: from the journal, else a run; nullopt when stopped by the budget or
  // a signal before it started (or while it ran: an interrupted run is not recorded).
  std::optional<Record> evaluate(int index, const std::string& stage, const std::vector<double>& u) {
    if (auto r = journal_.find(index, u)) {
      store(*r, true);
      return r;
    }
    if (over_budget()) return std::nullopt;
    slots_.acquire();
    struct Release {
      Slots& s;
      ~Release() { s.release(); }
    } rel{slots_};
    if (over_budget()) return std::nullopt;
    const fs::path dir = out_ / "evals" / fmt::format("{:04d}", index);
    std::error_code ec;
    fs::remove_all(dir, ec);  // a killed calibration's unfinished run
    fs::create_directories(dir);
    std::vector<std::string> argv{exe_, "run", c_.case_path, "--out", dir.string(), "-q", "--threads", "1"};
    for (const auto& s : sets_for(u)) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    const ProcessResult p = run_process(argv, (dir / "log.txt").string(), c_.timeout, &g_stop);
    if (p.interrupted) return std::nullopt;
    Record r;
    r.index = index;
    r.stage = stage;
    r.u = u;
    r.exit_code = p.timed_out ? 124 : p.exit_code;
    r.wall_seconds = p.wall_seconds;
    const bool accepted =
        !p.timed_out && std::find(c_.accept_exit.begin(), c_.accept_exit.end(), p.exit_code) != c_.accept_exit.end();
    if (!accepted) {
      r.terms.objective = c_.optimiser.failed_objective;
      r.terms.features.assign(c_.features.size(), NAN);
      r.terms.errors.assign(c_.features.size(), NAN);
      r.terms.failure = p.timed_out
                            ? fmt::format("timed out after {:g} s (killed)", c_.timeout)
                            : fmt::format("granum run exited with {} ({})", r.exit_code, exit_meaning(r.exit_code));
    } else {
      std::optional<Curve> sim;
      std::string bad;
      try {
        sim = read_curve((dir / c_.simulated.file).string(), c_.simulated.x, c_.simulated.y, false);
      } catch (const InputError& e) {
        bad = e.what();
      }
      std::vector<double> json(c_.features.size(), NAN);
      bool need_json = false;
      for (const auto& f : c_.features) need_json |= f.kind == FeatureKind::json;
      if (need_json) {
        const std::string text = slurp(dir / "run.json");
        for (std::size_t i = 0; i < c_.features.size(); ++i)
          if (c_.features[i].kind == FeatureKind::json) json[i] = json_number(text, c_.features[i].path).value_or(NAN);
      }
      r.terms = evaluate_objective(c_, t_, sim, json);
      if (!bad.empty() && !r.terms.ok) r.terms.failure = bad;
    }
    journal_.append(r);
    store(r, false);
    return r;
  }

  void store(const Record& r, bool replayed) {
    std::lock_guard<std::mutex> l(m_);
    all_[r.index] = r;
    (replayed ? replayed_ : run_)++;
    if (!replayed) run_seconds_ += r.wall_seconds;
    if (r.terms.ok && (best_ < 0 || r.terms.objective < all_[best_].terms.objective ||
                       (r.terms.objective == all_[best_].terms.objective && r.index < best_)))
      best_ = r.index;
    if (quiet_) return;
    int failed = 0;
    for (const auto& [k, v] : all_) failed += !v.terms.ok;
    const int done = replayed_ + run_;
    const int left = std::max(0, planned_ - done);
    const double per = run_ > 0 ? run_seconds_ / run_ : 0;
    const int eta = static_cast<int>(std::lround(per * left / workers_));
    std::fprintf(stderr, "calibrate: %d/%d evaluations (%d from the journal, %d failed), best J = %s, ETA %d:%02d\n",
                 done, planned_, replayed_, failed,
                 best_ < 0 ? "none" : fmt::format("{:.4g} (#{:04d})", all_[best_].terms.objective, best_).c_str(),
                 eta / 60, eta % 60);
  }

  // Runs `jobs` (index, u) N at a time.
  void batch(const std::vector<std::pair<int, std::vector<double>>>& jobs, const std::string& stage) {
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    std::exception_ptr err;
    std::mutex em;
    for (int w = 0; w < std::min<int>(workers_, static_cast<int>(jobs.size())); ++w)
      pool.emplace_back([&] {
        try {
          for (std::size_t k = next++; k < jobs.size(); k = next++) evaluate(jobs[k].first, stage, jobs[k].second);
        } catch (...) {
          std::lock_guard<std::mutex> l(em);
          err = std::current_exception();
          g_stop = true;
        }
      });
    for (auto& t : pool) t.join();
    if (err) std::rethrow_exception(err);
  }

  std::map<int, Record> all() const {
    std::lock_guard<std::mutex> l(m_);
    return all_;
  }
  int best() const { return best_; }
  int run_count() const { return run_; }
  int replayed_count() const { return replayed_; }
  void plan(int n) { planned_ = n; }

 private:
  const CalibrationConfig& c_;
  const Target& t_;
  fs::path out_;
  Journal& journal_;
  Slots slots_;
  int workers_;
  bool quiet_;
  std::string exe_;
  std::chrono::steady_clock::time_point t0_;
  mutable std::mutex m_;
  std::map<int, Record> all_;
  int best_ = -1, run_ = 0, replayed_ = 0, planned_ = 0;
  double run_seconds_ = 0;
};

// The case must accept every fixed --set and every parameter key (each checked alone, so the
// message names the parameter), and `granum check` must pass at the middle of the box.
void check_case(const CalibrationConfig& c, const fs::path& log, bool run_check = true) {
  try {
    app::load_case(c.case_path, c.sets);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("{}: set = [...]: the case {} does not accept it: {}", c.case_where, c.case_path, e.what()));
  }
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    std::vector<std::string> s = c.sets;
    s.push_back(fmt::format("{}={:.17g}", p.key, p.value(0.5)));
    try {
      app::load_case(c.case_path, s);
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("{}: parameter[{}].key = \"{}\": not a key the case {} accepts: {}; expected a "
                      "numeric case-file key as --set names it",
                      p.where, i + 1, p.key, c.case_path, e.what()));
    }
    for (double u : {0.0, 1.0}) {
      std::vector<std::string> b = c.sets;
      b.push_back(fmt::format("{}={:.17g}", p.key, p.value(u)));
      try {
        app::load_case(c.case_path, b);
      } catch (const InputError& e) {
        throw InputError(
            fmt::format("{}: parameter[{}] bound {:g}: the case refuses it: {}; expected bounds inside "
                        "the key's range",
                        p.where, i + 1, p.value(u), e.what()));
      }
    }
  }
  if (!run_check) return;
  std::vector<std::string> argv{self_executable(), "check", c.case_path};
  std::vector<double> mid(c.parameters.size(), 0.5);
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    argv.push_back("--set");
    argv.push_back(fmt::format("{}={:.17g}", c.parameters[i].key, c.parameters[i].value(0.5)));
  }
  for (const auto& s : c.sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const ProcessResult p = run_process(argv, log.string(), 600, &g_stop);
  if (p.exit_code != 0)
    throw InputError(fmt::format("{}: case = \"{}\": the case does not check (granum check exited with {}; {}):\n{}",
                                 c.case_where, c.case_path, p.exit_code, log.string(), tail(slurp(log), 6)));
}

void prepare(const CalibrationConfig& c, const fs::path& out, bool quiet) {
  if (c.prepare.empty()) return;
  const fs::path dir = out / "prepare";
  if (slurp(dir / "run.json").find("\"status\": \"completed\"") != std::string::npos) return;  // a resume
  if (!quiet)
    std::fprintf(stderr, "calibrate: preparing once: granum run %s --out %s\n", c.prepare.c_str(), dir.c_str());
  fs::create_directories(dir);
  const ProcessResult p = run_process({self_executable(), "run", c.prepare, "--out", dir.string(), "-q"},
                                      (dir / "log.txt").string(), 1e9, &g_stop);
  if (p.exit_code != 0)
    throw std::runtime_error(fmt::format("the preparation run {} exited with {} ({}); see {}", c.prepare, p.exit_code,
                                         exit_meaning(p.exit_code), (dir / "log.txt").string()));
}

int run(const CalibrateArgs& a) {
  const CalibrationConfig c = load_calibration(a.file);
  const Target t = make_target(c);
  if (a.check) {
    // the case's `granum check` needs what a prepare case makes: without one it runs here
    const fs::path log = fs::temp_directory_path() / fmt::format("granum_calibrate_check_{}.log", ::getpid());
    check_case(c, log, c.prepare.empty());
    std::error_code ec;
    fs::remove(log, ec);
    std::printf("%s: %zu parameters, %zu features, %s; the case %s\n", a.file.c_str(), c.parameters.size(),
                c.features.size(),
                t.measured ? fmt::format("measured: {} repeats, {} points", t.measured->repeats, t.measured->x.size()).c_str()
                           : "no measured curve",
                c.prepare.empty() ? "checks" : "accepts every key (granum check of the case needs the prepare run)");
    return app::exit_ok;
  }
  const fs::path out = !a.out.empty() ? fs::path(a.out) : fs::path("runs") / fs::path(a.file).stem();
  if (!a.resume && fs::exists(out / "journal.txt"))
    throw InputError(
        fmt::format("{}: a calibration journal is already there; continue it with --resume, or give "
                    "another --out",
                    (out / "journal.txt").string()));
  fs::create_directories(out);
  std::vector<std::string> inputs{c.text, slurp(c.case_path), c.prepare.empty() ? "" : slurp(c.prepare)};
  for (const auto& f : c.measured.files) inputs.push_back(slurp(f));
  const std::string hash = input_hash(inputs);
  prepare(c, out, a.quiet);
  check_case(c, out / "check.log");
  Journal journal((out / "journal.txt").string(), hash, a.resume);
  const int workers = a.workers > 0 ? a.workers : c.workers;
  Calibration cal(c, t, out, journal, workers, a.quiet);
  const auto& o = c.optimiser;
  const std::size_t P = c.parameters.size();

  const int M = std::min(o.global_points, o.max_evaluations);
  const int K = o.local == "none" ? 0 : std::min(o.local_starts, M);
  const int L = K > 0 ? std::min(o.local_evaluations, (o.max_evaluations - M) / K) : 0;
  cal.plan(M + K * L + 2 * static_cast<int>(P));
  Summary s;

  // global stage
  std::vector<std::pair<int, std::vector<double>>> jobs;
  for (int k = 0; k < M; ++k) jobs.emplace_back(k, halton_point(static_cast<std::uint64_t>(k), P, o.seed));
  cal.batch(jobs, "global");

  // local stage from the K best successful global points (ties: the lower index)
  std::map<int, Record> g = cal.all();
  std::vector<const Record*> ranked;
  for (const auto& [k, r] : g)
    if (r.terms.ok && k < M) ranked.push_back(&r);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Record* x, const Record* y) { return x->terms.objective < y->terms.objective; });
  const int starts = L > 0 ? std::min<int>(K, static_cast<int>(ranked.size())) : 0;
  s.local_stops.assign(static_cast<std::size_t>(starts), "");
  std::vector<std::thread> locals;
  std::exception_ptr err;
  std::mutex em;
  for (int j = 0; j < starts && !cal.over_budget(); ++j) {
    locals.emplace_back([&, j] {
      try {
        const Record& st = *ranked[static_cast<std::size_t>(j)];
        int k = 0;
        const UnitObjective f = [&](const std::vector<double>& u) -> std::optional<double> {
          for (const auto& [gi, gr] : g)  // a global point again (the start): its result, no run
            if (gr.u == u) return gr.terms.objective;
          const auto r = cal.evaluate(M + j * L + k++, "local", u);
          if (!r) return std::nullopt;
          return r->terms.objective;
        };
        const LocalResult lr = local_search(o.local, st.u, st.terms.objective, L, o.xtol, o.initial_step, f);
        s.local_stops[static_cast<std::size_t>(j)] = lr.stop;
      } catch (...) {
        std::lock_guard<std::mutex> l(em);
        err = std::current_exception();
        g_stop = true;
      }
    });
  }
  for (auto& th : locals) th.join();
  if (err) std::rethrow_exception(err);

  // one-at-a-time sensitivity around the best point: u* -+ h e_i (extra evaluations)
  const int best = cal.best();
  if (best >= 0 && !cal.over_budget()) {
    const Record b = cal.all().at(best);
    const int base = M + K * L;
    jobs.clear();
    for (std::size_t i = 0; i < P; ++i)
      for (int sgn : {-1, 1}) {
        std::vector<double> u = b.u;
        u[i] = std::clamp(u[i] + sgn * o.sensitivity_step, 0.0, 1.0);
        jobs.emplace_back(base + 2 * static_cast<int>(i) + (sgn > 0), u);
      }
    cal.batch(jobs, "sensitivity");
    const auto all = cal.all();
    double smax = 0;
    for (std::size_t i = 0; i < P; ++i) {
      Sensitivity x;
      const auto m = all.find(base + 2 * static_cast<int>(i)), p = all.find(base + 2 * static_cast<int>(i) + 1);
      if (m == all.end() || p == all.end()) break;
      x.minus = m->second.terms.objective;
      x.plus = p->second.terms.objective;
      x.s = 0.5 * (x.minus + x.plus) - b.terms.objective;
      smax = std::max(smax, x.s);
      s.sensitivity.push_back(x);
    }
    for (auto& x : s.sensitivity) x.identifiable = x.s > std::max(o.identifiable_threshold * smax, 1e-9);
  }
  s.best = cal.best();
  s.evaluations_run = cal.run_count();
  s.evaluations_replayed = cal.replayed_count();
  s.wall_seconds = cal.seconds();
  if (g_stop)
    s.status = "interrupted";
  else if (s.best < 0)
    s.status = "no_success";
  else if (cal.over_budget())
    s.status = "wall_time_budget";
  const auto all = cal.all();
  write_evaluations_csv(out / "evaluations.csv", c, all);
  write_measured_csv(out / "measured.csv", t);
  write_calibration_json(out / "calibration.json", c, t, all, s);
  if (g_stop) {
    std::fprintf(stderr, "calibrate: interrupted; continue with: granum calibrate %s --out %s --resume\n",
                 a.file.c_str(), out.c_str());
    return app::exit_interrupted;
  }
  if (s.best < 0) {
    std::fprintf(stderr, "calibrate: no evaluation succeeded (see evaluations.csv and evals/*/log.txt in %s)\n",
                 out.c_str());
    return app::exit_incomplete;
  }
  plot_report(out);
  const Record& b = all.at(s.best);
  std::printf("calibrate: best J = %.6g (evaluation %04d of %zu; %d run, %d from the journal)\n", b.terms.objective,
              b.index, all.size(), s.evaluations_run, s.evaluations_replayed);
  for (std::size_t i = 0; i < P; ++i)
    std::printf(
        "  %s = %.6g %s%s\n", c.parameters[i].key.c_str(), c.parameters[i].value(b.u[i]), c.parameters[i].unit.c_str(),
        i < s.sensitivity.size() && !s.sensitivity[i].identifiable ? "  (not identifiable from these data)" : "");
  std::printf("  report: %s/calibration.json\n", out.c_str());
  return app::exit_ok;
}

}  // namespace

int cmd_calibrate(const CalibrateArgs& a) {
  g_stop = false;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  try {
    return run(a);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granum: error: %s\n", e.what());
    return app::exit_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granum: error: %s\n", e.what());
    return app::exit_runtime;
  }
}

}  // namespace granum::calibrate
