// CsvLog: a CSV file (series.csv, events.csv) kept whole in memory and rewritten atomically
// (io::write_atomically: temporary file, fsync, rename) at each flush. A run killed at any
// instant leaves the previous complete file, never half a line; the cost is a rewrite of the
// file per flush, which is why the runner flushes at most every `flush_interval` of wall clock
// (and always at stage ends, checkpoints and the end of the run).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace granum::app {

class CsvLog {
 public:
  CsvLog() = default;
  CsvLog(std::filesystem::path path, std::string header);
  void add_row(const std::string& line);  // without the newline
  // Writes the file when rows were added since the last flush.
  void flush();
  // Restart: takes the rows of an earlier run whose second column (step) is <= `step`.
  void adopt(const std::filesystem::path& earlier, std::int64_t step);
  const std::filesystem::path& path() const { return path_; }
  std::size_t rows() const { return rows_; }

 private:
  std::filesystem::path path_;
  std::string text_;
  std::size_t rows_ = 0;
  bool dirty_ = true;
};

// A CSV field in quotes when it needs them (a comma, a quote or a newline).
std::string csv_quote(const std::string& s);

}  // namespace granum::app
