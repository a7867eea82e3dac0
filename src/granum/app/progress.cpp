#include "granum/app/progress.hpp"

#include "granum/app/runner.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <utility>

#include <fmt/format.h>

namespace granum::app {

Progress::Progress(bool quiet, double plain_every, Sink sink)
    : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0), plain_every_(plain_every), sink_(std::move(sink)) {}

std::string format_duration(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "?";
  const long long t = std::llround(s);
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{}:{:02}", t / 60, t % 60);
}

void Progress::update(double now, const ProgressInfo& p) {
  if (quiet_) return;
  if (now - last_ < (tty_ || sink_ ? 0.2 : plain_every_)) return;
  last_ = now;
  if (sink_) {
    sink_(p);
    return;
  }
  const std::string pct = p.fraction >= 0 ? fmt::format("{:5.1f}%", 100 * std::min(1.0, p.fraction)) : "   ..";
  std::string line = fmt::format("[{} {}] t = {:.6g} s, step {}, {:.3g} steps/s, ETA {}{}", p.stage, pct, p.time,
                                 p.step, p.steps_per_second, p.eta_seconds >= 0 ? format_duration(p.eta_seconds) : "?",
                                 p.quantity.empty() ? "" : ", " + p.quantity);
  if (tty_) {
    std::fprintf(stderr, "\r%-110s", line.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Progress::clear() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r%-110s\r", "");
  std::fflush(stderr);
  drawn_ = false;
  last_ = -1e300;
}

// The runner's progress line (here beside the line's drawing; the runner keeps its state).
void Runner::report_progress() {
  if (!progress_.active() || decomposed()) return;  // its quantities would be collective, its line one rank's
  const double now = wall_now();
  const sim::Simulation& sim = *b_.sim;
  const StageSpec& s = c_.stages[std::min<std::size_t>(st_.stage, c_.stages.size() - 1)];
  ProgressInfo p;
  p.stage = fmt::format("{} {}/{}", s.name, std::min<std::size_t>(st_.stage + 1, c_.stages.size()), c_.stages.size());
  p.time = sim.time();
  p.step = sim.step_count();
  const double dw = now - stage_wall0_;
  p.steps_per_second = dw > 0 ? static_cast<double>(sim.step_count() - stage_wall_step0_) / dw : 0;
  const double elapsed = sim.time() - st_.stage_t0;
  switch (s.end) {
    case EndKind::time:
      p.fraction = elapsed / s.value;
      break;
    case EndKind::steps:
      p.fraction = static_cast<double>(sim.step_count() - st_.stage_step0) / s.value;
      break;
    case EndKind::kinetic_energy_below:
    case EndKind::kinetic_energy_per_grain_below:
    case EndKind::poured:
      p.fraction = s.max_time ? elapsed / *s.max_time : -1;
      break;
    default:
      p.fraction = std::max(0.0, stage_quantity(s) / s.value);
      break;
  }
  if (p.fraction > 0 && dw > 0 && (s.end == EndKind::time || s.end == EndKind::steps))
    p.eta_seconds = dw * (1 - p.fraction) / p.fraction;
  if (p.eta_seconds < 0 && s.max_time && p.steps_per_second > 0)  // an upper bound
    p.eta_seconds = (*s.max_time - elapsed) / sim.dt() / p.steps_per_second;
  p.quantity = stage_quantity_text(s);
  progress_.update(now, p);
}

}  // namespace granum::app
