// `granum calibrate CAL.toml --out DIR` (docs/calibration.md): prepares once, checks the case and
// every parameter key, runs the global, local and sensitivity stages through the journal and the
// workers, and writes the report. Returns the exit status (docs/cli.md).
#pragma once
#include <string>

namespace granum::calibrate {

struct CalibrateArgs {
  std::string file;
  std::string out;  // empty: runs/<calibration file stem>
  int workers = 0;  // 0: the file's
  bool resume = false;
  bool quiet = false;
  bool check = false;  // validate only: the file, the measured curves, the keys and the case
};

int cmd_calibrate(const CalibrateArgs& a);

}  // namespace granum::calibrate
