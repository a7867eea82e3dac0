#include "granum/app/csv_log.hpp"

#include <fstream>
#include <sstream>

#include "granum/io/atomic_file.hpp"

namespace granum::app {

CsvLog::CsvLog(std::filesystem::path path, std::string header)
    : path_(std::move(path)), text_(std::move(header) + "\n") {}

void CsvLog::add_row(const std::string& line) {
  text_ += line;
  text_ += '\n';
  ++rows_;
  dirty_ = true;
}

void CsvLog::flush() {
  if (!dirty_ || path_.empty()) return;
  io::write_atomically(path_, text_);
  dirty_ = false;
}

void CsvLog::adopt(const std::filesystem::path& earlier, std::int64_t step) {
  std::ifstream in(earlier);
  if (!in) return;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }  // ours is the same
    const auto c1 = line.find(',');
    const auto c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
    if (c2 == std::string::npos) continue;
    try {
      if (std::stoll(line.substr(c1 + 1, c2 - c1 - 1)) > step) continue;
    } catch (...) {
      continue;
    }
    add_row(line);
  }
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c == '\n' ? ' ' : c;
  }
  return o + "\"";
}

}  // namespace granum::app
