#include "granum/calibrate/report.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "granum/app/json_writer.hpp"
#include "granum/io/atomic_file.hpp"

namespace granum::calibrate {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

// "m" of "s [m]"
std::string unit_in(const std::string& header) {
  const auto a = header.rfind('['), b = header.rfind(']');
  return a != std::string::npos && b != std::string::npos && b > a ? header.substr(a + 1, b - a - 1) : "-";
}

std::string status_of(const Record& r) { return r.terms.ok ? "ok" : r.exit_code == 124 ? "timeout" : "failed"; }

}  // namespace

void write_evaluations_csv(const fs::path& file, const CalibrationConfig& c, const std::map<int, Record>& all) {
  std::string s = "index [-],stage,status,exit [-],objective [-],nrms [-],coverage [-],within_band [-]";
  for (const auto& p : c.parameters) s += fmt::format(",{} [{}]", p.key, p.unit.empty() ? "-" : p.unit);
  const std::string ux = unit_in(c.simulated.x), uy = unit_in(c.simulated.y);
  for (const auto& f : c.features) {
    const std::string u = f.kind == FeatureKind::peak || f.kind == FeatureKind::y_at_x        ? uy
                          : f.kind == FeatureKind::x_at_peak || f.kind == FeatureKind::x_at_y ? ux
                          : f.kind == FeatureKind::slope                                      ? uy + "/" + ux
                                                                                              : "json";
    s += fmt::format(",{} [{}],e.{} [-]", f.name, u, f.name);
  }
  s += ",wall [s],failure\n";
  for (const auto& [k, r] : all) {
    s += fmt::format("{},{},{},{},{},{},{},{}", k, r.stage, status_of(r), r.exit_code, num(r.terms.objective),
                     num(r.terms.nrms), num(r.terms.coverage), r.terms.within_band ? 1 : 0);
    for (std::size_t i = 0; i < c.parameters.size(); ++i) s += fmt::format(",{}", num(c.parameters[i].value(r.u[i])));
    for (std::size_t i = 0; i < c.features.size(); ++i)
      s += fmt::format(",{},{}", num(i < r.terms.features.size() ? r.terms.features[i] : NAN),
                       num(i < r.terms.errors.size() ? r.terms.errors[i] : NAN));
    std::string why = r.terms.failure;
    std::replace(why.begin(), why.end(), ',', ';');
    std::replace(why.begin(), why.end(), '\n', ' ');
    s += fmt::format(",{:.3f},{}\n", r.wall_seconds, why);
  }
  io::write_atomically(file, s);
}

void write_measured_csv(const fs::path& file, const Target& t) {
  std::string s = "x,y,lo,hi\n";
  if (t.measured)
    for (std::size_t k = 0; k < t.measured->x.size(); ++k)
      s += fmt::format("{},{},{},{}\n", num(t.measured->x[k]), num(t.measured->y[k]),
                       num(t.measured->has_band() ? t.measured->lo[k] : t.measured->y[k]),
                       num(t.measured->has_band() ? t.measured->hi[k] : t.measured->y[k]));
  io::write_atomically(file, s);
}

void write_calibration_json(const fs::path& file, const CalibrationConfig& c, const Target& t,
                            const std::map<int, Record>& all, const Summary& s) {
  app::JsonWriter w;
  w.begin_object();
  w.value("granum_version", GRANUM_VERSION);
  w.value("status", s.status);
  w.value("calibration_file", c.path);
  w.value("case", c.case_path);
  w.begin_object("simulated").value("file", c.simulated.file).value("x", c.simulated.x).value("y", c.simulated.y);
  w.end_object();
  w.begin_object("measured").value("repeats", t.measured ? t.measured->repeats : 0);
  w.value("band", t.measured && t.measured->has_band());
  w.value("range_lo", t.range_lo).value("range_hi", t.range_hi);
  w.end_object();
  int failed = 0;
  for (const auto& [k, r] : all) failed += !r.terms.ok;
  w.begin_object("evaluations")
      .value("total", static_cast<int>(all.size()))
      .value("run", s.evaluations_run)
      .value("from_journal", s.evaluations_replayed)
      .value("failed", failed)
      .value("wall_seconds", s.wall_seconds);
  w.begin_array("local_stops");
  for (const auto& x : s.local_stops) w.value("", x);
  w.end_array();
  w.end_object();
  if (s.best >= 0) {
    const Record& b = all.at(s.best);
    w.begin_object("best");
    w.value("index", b.index).value("run", fmt::format("evals/{:04d}", b.index)).value("objective", b.terms.objective);
    w.value("nrms", b.terms.nrms).value("coverage", b.terms.coverage).value("within_band", b.terms.within_band);
    w.begin_object("parameters");
    for (std::size_t i = 0; i < c.parameters.size(); ++i) w.value(c.parameters[i].key, c.parameters[i].value(b.u[i]));
    w.end_object();
    w.begin_array("features");
    for (std::size_t i = 0; i < c.features.size(); ++i) {
      w.begin_object();
      w.value("name", c.features[i].name).value("kind", to_string(c.features[i].kind));
      w.value("target", t.features[i])
          .value("simulated", b.terms.features[i])
          .value("relative_error", b.terms.errors[i]);
      w.value("weight", c.features[i].weight);
      w.end_object();
    }
    w.end_array();
    w.end_object();
    // uncertainty: the range of each parameter over the evaluations whose curve stays inside the
    // measured band, or (no band) whose objective is within band_tolerance of the best
    const bool band = t.measured && t.measured->has_band();
    const double jmax = b.terms.objective * (1 + c.optimiser.band_tolerance);
    std::vector<double> lo(c.parameters.size(), INFINITY), hi(c.parameters.size(), -INFINITY);
    int n = 0;
    for (const auto& [k, r] : all) {
      if (!r.terms.ok || !(band ? r.terms.within_band : r.terms.objective <= jmax)) continue;
      ++n;
      for (std::size_t i = 0; i < c.parameters.size(); ++i) {
        lo[i] = std::min(lo[i], c.parameters[i].value(r.u[i]));
        hi[i] = std::max(hi[i], c.parameters[i].value(r.u[i]));
      }
    }
    w.begin_object("uncertainty");
    w.value("criterion", band ? "the simulated curve within the measured band"
                              : fmt::format("objective <= best (1 + {:g})", c.optimiser.band_tolerance));
    w.value("evaluations", n);
    w.begin_array("parameters");
    for (std::size_t i = 0; i < c.parameters.size(); ++i) {
      w.begin_object().value("key", c.parameters[i].key).value("unit", c.parameters[i].unit);
      w.value("best", c.parameters[i].value(b.u[i]));
      // a parameter the data do not identify is constrained by nothing but its bounds
      const bool free = i < s.sensitivity.size() && !s.sensitivity[i].identifiable;
      w.value("lo", free ? c.parameters[i].lo
                    : n  ? lo[i]
                         : NAN)
          .value("hi", free ? c.parameters[i].hi
                       : n  ? hi[i]
                            : NAN);
      w.value("identifiable", !free);
      w.value("bound_lo", c.parameters[i].lo).value("bound_hi", c.parameters[i].hi);
      w.end_object();
    }
    w.end_array();
    w.end_object();
    w.begin_object("sensitivity");
    w.value("step", c.optimiser.sensitivity_step).value("identifiable_threshold", c.optimiser.identifiable_threshold);
    w.begin_array("parameters");
    for (std::size_t i = 0; i < s.sensitivity.size(); ++i) {
      const Sensitivity& x = s.sensitivity[i];
      w.begin_object().value("key", c.parameters[i].key);
      w.value("objective_minus", x.minus).value("objective_plus", x.plus).value("sensitivity", x.s);
      w.value("identifiable", x.identifiable);
      w.end_object();
    }
    w.end_array();
    w.begin_array("not_identifiable");
    for (std::size_t i = 0; i < s.sensitivity.size(); ++i)
      if (!s.sensitivity[i].identifiable) w.value("", c.parameters[i].key);
    w.end_array();
    w.end_object();
  }
  w.end_object();
  io::write_atomically(file, w.str());
}

bool plot_report(const fs::path& dir) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("GRANUM_CALIBRATE_PLOT_SCRIPT")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path d = exe.parent_path();
    candidates.push_back(d / ".." / "share" / "granum" / "granum_calibrate_plot.py");
    for (int k = 0; k < 5 && !d.empty(); ++k, d = d.parent_path())
      candidates.push_back(d / "scripts" / "granum_calibrate_plot.py");
  }
  candidates.push_back(fs::path(GRANUM_SOURCE_DIR) / "scripts" / "granum_calibrate_plot.py");
  fs::path script;
  for (const auto& c : candidates)
    if (fs::is_regular_file(c)) {
      script = c;
      break;
    }
  if (script.empty() || !fs::exists("/usr/bin/python3")) {
    std::fprintf(stderr,
                 "calibrate: warning: no plots (scripts/granum_calibrate_plot.py or /usr/bin/python3 missing)\n");
    return false;
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const std::string s = script.string(), d = dir.string();
    ::execl("/usr/bin/python3", "python3", s.c_str(), d.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) std::fprintf(stderr, "calibrate: warning: the plot script failed (matplotlib missing?)\n");
  return ok;
}

}  // namespace granum::calibrate
