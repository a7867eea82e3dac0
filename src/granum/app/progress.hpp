// Progress: on a terminal one live line on stderr, redrawn with \r (stage, % of the stage,
// simulated time, steps/s, ETA, the stage's key quantity); otherwise a plain line every few
// seconds, so that logs of batch jobs stay readable. --quiet turns it off. Given a sink (Python's,
// a notebook's line), the progress goes there instead, at most every 0.2 s.
#pragma once
#include <functional>
#include <string>

namespace granum::app {

struct ProgressInfo {
  std::string stage;
  double fraction = -1;  // of the stage, in [0, 1]; < 0 unknown
  double time = 0;       // simulated [s]
  long long step = 0;
  double steps_per_second = 0;
  double eta_seconds = -1;  // < 0 unknown
  std::string quantity;     // e.g. "F_n(lid) = 12.3 N / 100 N"
};

class Progress {
 public:
  using Sink = std::function<void(const ProgressInfo&)>;
  Progress(bool quiet, double plain_every, Sink sink = {});
  // Called often; draws at most every 0.2 s (terminal) or plain_every s (not a terminal).
  void update(double wall_now, const ProgressInfo& info);
  // Ends the live line before other output.
  void clear();
  bool active() const { return !quiet_; }

 private:
  bool quiet_, tty_;
  double plain_every_, last_ = 0;  // the first line after one interval, when the speed means something
  bool drawn_ = false;
  Sink sink_;
};

std::string format_duration(double seconds);

}  // namespace granum::app
