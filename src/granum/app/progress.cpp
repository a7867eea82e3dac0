#include "granum/app/progress.hpp"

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

}  // namespace granum::app
