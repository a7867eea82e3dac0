// The journal: DIR/journal.txt, one line per finished evaluation, appended and fsync'd as each
// finishes, so that a calibration stopped at any instant (Ctrl-C, kill -9) loses no finished
// evaluation. It is a memo, not a log to replay blindly: on --resume the optimiser runs its
// deterministic sequence again and takes each evaluation whose index the journal holds from it
// instead of running it, after checking that the journal's unit-space vector is bit for bit the
// one requested (the vectors are printed exactly, as C99 hex floats %a). The first line holds a
// hash of the inputs (calibration file, case file, measured files): another input refuses the
// resume. A torn last line (a kill inside a write) is dropped.
//
// A line: `NNNN stage=S exit=E ok=0|1 J=.. nrms=.. cov=.. band=0|1 u=..;.. f=..;.. e=..;.. wall=SECONDS
// fail=WHY` (everything but wall= is deterministic).
#pragma once
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "granum/calibrate/objective.hpp"

namespace granum::calibrate {

struct Record {
  int index = 0;
  std::string stage;  // global, local, sensitivity
  std::vector<double> u;
  int exit_code = 0;  // of `granum run` (-1: not run); 128 + signal; 124: timed out
  Terms terms;
  double wall_seconds = 0;
};

std::string format_record(const Record& r);
std::optional<Record> parse_record(const std::string& line);

// FNV-1a of the strings, as 16 hex digits.
std::string input_hash(const std::vector<std::string>& texts);

class Journal {
 public:
  // Creates `path` (InputError when it exists and not `resume`), or on `resume` reads it.
  Journal(const std::string& path, const std::string& hash, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // The finished evaluation `index`, when the journal holds it; InputError when its vector is not `u`.
  std::optional<Record> find(int index, const std::vector<double>& u) const;
  void append(const Record& r);  // thread-safe; written and fsync'd before it returns
  std::size_t replayed() const { return memo_.size(); }

 private:
  std::string path_;
  int fd_ = -1;
  std::map<int, Record> memo_;
  mutable std::mutex m_;
};

}  // namespace granum::calibrate
