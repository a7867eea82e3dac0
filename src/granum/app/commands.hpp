// The subcommands of the granum program, each returning its exit status (docs/cli.md):
//   0 success, 1 runtime error (I/O, internal), 2 bad input or usage (case file, --set,
//   checkpoint file), 3 numerical blow-up, 4 interrupted by SIGINT/SIGTERM with a checkpoint.
// apps/granum/main.cpp parses the command line (CLI11) and calls these.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace granum::parallel {
class Comm;
}

namespace granum::app {

enum ExitCode : int {
  exit_ok = 0,
  exit_runtime = 1,
  exit_input = 2,
  exit_blow_up = 3,
  exit_interrupted = 4,
  exit_incomplete = 5
};

struct RunArgs {
  std::string case_path;  // run, check; the checkpoint for restart
  std::string out;        // empty: [output] dir, else runs/<case name>
  int threads = 0;        // 0: [simulation] threads, else OpenMP's default
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;  // --set KEY=VALUE
  bool quiet = false;
  bool accept_changed = false;  // restart: continue although an input file changed
  std::string command_line;
  // The ranks when started under mpirun (apps/granum/main.cpp); null: one process.
  parallel::Comm* comm = nullptr;
};

int cmd_run(const RunArgs& a);
int cmd_check(const RunArgs& a);
int cmd_restart(const RunArgs& a);
// The key tables of `section` (every table when empty) as docs/case-file.md carries them.
// `extra` (the calibration file's, docs/calibration.md) are printed only when named: by their
// section or their group.
struct KeyTable;
int cmd_keys(const std::string& section, const std::vector<const KeyTable*>& extra = {});
int cmd_plot(const std::string& run_dir);

}  // namespace granum::app
