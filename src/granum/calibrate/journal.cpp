#include "granum/calibrate/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "granum/core/error.hpp"

namespace granum::calibrate {

namespace {

constexpr const char* header_prefix = "# granum calibration journal 1 inputs ";

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

std::string list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) s += ';';
    s += hex(v[k]);
  }
  return s.empty() ? "-" : s;
}

bool read_list(const std::string& s, std::vector<double>& out) {
  out.clear();
  if (s == "-") return true;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = std::min(s.find(';', a), s.size());
    const std::string cell = s.substr(a, b - a);
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0') return false;
    out.push_back(v);
    a = b + 1;
  }
  return true;
}

}  // namespace

std::string format_record(const Record& r) {
  const Terms& t = r.terms;
  std::string why = t.failure;
  for (char& c : why)
    if (c == '\n') c = ' ';
  return fmt::format("{:04d} stage={} exit={} ok={} J={} nrms={} cov={} band={} u={} f={} e={} wall={:.3f} fail={}\n",
                     r.index, r.stage, r.exit_code, t.ok ? 1 : 0, hex(t.objective), hex(t.nrms), hex(t.coverage),
                     t.within_band ? 1 : 0, list(r.u), list(t.features), list(t.errors), r.wall_seconds, why);
}

std::optional<Record> parse_record(const std::string& line) {
  Record r;
  std::istringstream in(line);
  std::string tok;
  if (!(in >> tok)) return std::nullopt;
  char* end = nullptr;
  r.index = static_cast<int>(std::strtol(tok.c_str(), &end, 10));
  if (*end != '\0') return std::nullopt;
  int seen = 0;
  while (in >> tok) {
    const auto eq = tok.find('=');
    if (eq == std::string::npos) return std::nullopt;
    const std::string k = tok.substr(0, eq), v = tok.substr(eq + 1);
    ++seen;
    if (k == "stage")
      r.stage = v;
    else if (k == "exit")
      r.exit_code = std::atoi(v.c_str());
    else if (k == "ok")
      r.terms.ok = v == "1";
    else if (k == "J")
      r.terms.objective = std::strtod(v.c_str(), nullptr);
    else if (k == "nrms")
      r.terms.nrms = std::strtod(v.c_str(), nullptr);
    else if (k == "cov")
      r.terms.coverage = std::strtod(v.c_str(), nullptr);
    else if (k == "band")
      r.terms.within_band = v == "1";
    else if (k == "u"   ? !read_list(v, r.u)
             : k == "f" ? !read_list(v, r.terms.features)
             : k == "e" ? !read_list(v, r.terms.errors)
                        : false)
      return std::nullopt;
    else if (k == "wall")
      r.wall_seconds = std::strtod(v.c_str(), nullptr);
    else if (k == "fail") {
      std::string rest;
      std::getline(in, rest);
      r.terms.failure = v + rest;
      break;
    }
  }
  if (seen < 11) return std::nullopt;
  return r;
}

std::string input_hash(const std::vector<std::string>& texts) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& t : texts) {
    for (unsigned char c : t) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;  // a separator: ("ab", "c") is not ("a", "bc")
  }
  return fmt::format("{:016x}", h);
}

Journal::Journal(const std::string& path, const std::string& hash, bool resume) : path_(path) {
  namespace fs = std::filesystem;
  const bool exists = fs::exists(path);
  if (exists && !resume)
    throw InputError(
        fmt::format("{}: a calibration journal is already there; continue it with --resume, or give "
                    "another --out",
                    path));
  if (exists) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const std::size_t last_nl = text.rfind('\n');
    const std::size_t keep = last_nl == std::string::npos ? 0 : last_nl + 1;  // a torn last line is dropped
    std::istringstream lines(text.substr(0, keep));
    std::string line;
    int no = 0;
    while (std::getline(lines, line)) {
      ++no;
      if (no == 1) {
        if (line.rfind(header_prefix, 0) != 0)
          throw InputError(fmt::format("{}:1: not a granum calibration journal", path));
        if (line.substr(std::strlen(header_prefix)) != hash)
          throw InputError(fmt::format(
              "{}:1: the journal was written for other inputs (inputs {} here, {} now): the calibration file, the case "
              "file or a measured file changed; start again with another --out",
              path, line.substr(std::strlen(header_prefix)), hash));
        continue;
      }
      const auto r = parse_record(line);
      if (!r) throw InputError(fmt::format("{}:{}: not a journal line: {}", path, no, line));
      memo_[r->index] = *r;
    }
    if (keep < text.size()) {
      if (::truncate(path.c_str(), static_cast<off_t>(keep)) != 0)
        throw std::runtime_error(fmt::format("{}: cannot drop the torn last line", path));
    }
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot open for appending", path));
    if (no == 0) {
      const std::string h = std::string(header_prefix) + hash + "\n";
      if (::write(fd_, h.data(), h.size()) != static_cast<ssize_t>(h.size()))
        throw std::runtime_error(fmt::format("{}: cannot write", path));
    }
  } else {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot create the journal", path));
    const std::string h = std::string(header_prefix) + hash + "\n";
    if (::write(fd_, h.data(), h.size()) != static_cast<ssize_t>(h.size()) || ::fsync(fd_) != 0)
      throw std::runtime_error(fmt::format("{}: cannot write", path));
  }
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<Record> Journal::find(int index, const std::vector<double>& u) const {
  std::lock_guard<std::mutex> l(m_);
  const auto it = memo_.find(index);
  if (it == memo_.end()) return std::nullopt;
  bool same = it->second.u.size() == u.size();
  for (std::size_t k = 0; same && k < u.size(); ++k) same = std::memcmp(&u[k], &it->second.u[k], sizeof(double)) == 0;
  if (!same)
    throw InputError(
        fmt::format("{}: evaluation {:04d} of the journal is at another point than the calibration asks "
                    "for now; the journal is not this calibration's (start again with another --out)",
                    path_, index));
  return it->second;
}

void Journal::append(const Record& r) {
  const std::string line = format_record(r);
  std::lock_guard<std::mutex> l(m_);
  if (::write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) || ::fsync(fd_) != 0)
    throw std::runtime_error(fmt::format("{}: cannot write the journal (disk full?)", path_));
  memo_[r.index] = r;
}

}  // namespace granum::calibrate
