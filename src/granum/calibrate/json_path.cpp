#include "granum/calibrate/json_path.hpp"

#include <cctype>
#include <cstdlib>
#include <vector>

namespace granum::calibrate {

namespace {

// One step of a path: an object key or an array index.
struct Step {
  std::string key;
  int index = -1;
};

std::optional<std::vector<Step>> split_path(const std::string& p) {
  std::vector<Step> out;
  std::size_t i = 0;
  while (i < p.size()) {
    if (p[i] == '.') {
      ++i;
      continue;
    }
    if (p[i] == '[') {
      const std::size_t e = p.find(']', i);
      if (e == std::string::npos) return std::nullopt;
      Step s;
      s.index = std::atoi(p.substr(i + 1, e - i - 1).c_str());
      out.push_back(s);
      i = e + 1;
      continue;
    }
    std::size_t e = i;
    while (e < p.size() && p[e] != '.' && p[e] != '[') ++e;
    out.push_back(Step{p.substr(i, e - i), -1});
    i = e;
  }
  return out;
}

// A recursive-descent reader that walks the text, following the path and skipping the rest.
struct Reader {
  const std::string& s;
  std::size_t i = 0;
  bool bad = false;

  void ws() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool string(std::string* out) {
    if (i >= s.size() || s[i] != '"') return false;
    ++i;
    while (i < s.size() && s[i] != '"') {
      if (s[i] == '\\') {
        ++i;
        if (i < s.size() && out) *out += s[i];
      } else if (out) {
        *out += s[i];
      }
      ++i;
    }
    if (i >= s.size()) return false;
    ++i;
    return true;
  }
  // Reads one value; when `path` is not empty follows it; `found` gets the number at its end.
  bool value(const std::vector<Step>& path, std::size_t depth, std::optional<double>& found) {
    ws();
    if (i >= s.size()) return false;
    const bool target = depth == path.size();
    if (s[i] == '{') {
      ++i;
      ws();
      if (i < s.size() && s[i] == '}') return ++i, true;
      for (;;) {
        ws();
        std::string key;
        if (!string(&key)) return false;
        ws();
        if (i >= s.size() || s[i] != ':') return false;
        ++i;
        const bool follow = !target && depth < path.size() && path[depth].index < 0 && path[depth].key == key;
        std::optional<double> sink;
        if (!value(path, follow ? depth + 1 : path.size() + 1, follow ? found : sink)) return false;
        ws();
        if (i < s.size() && s[i] == ',') {
          ++i;
          continue;
        }
        if (i < s.size() && s[i] == '}') return ++i, true;
        return false;
      }
    }
    if (s[i] == '[') {
      ++i;
      ws();
      if (i < s.size() && s[i] == ']') return ++i, true;
      for (int k = 0;; ++k) {
        const bool follow = !target && depth < path.size() && path[depth].index == k;
        std::optional<double> sink;
        if (!value(path, follow ? depth + 1 : path.size() + 1, follow ? found : sink)) return false;
        ws();
        if (i < s.size() && s[i] == ',') {
          ++i;
          continue;
        }
        if (i < s.size() && s[i] == ']') return ++i, true;
        return false;
      }
    }
    if (s[i] == '"') return string(nullptr);
    for (const char* lit : {"true", "false", "null"}) {
      const std::string l(lit);
      if (s.compare(i, l.size(), l) == 0) {
        i += l.size();
        return true;
      }
    }
    char* end = nullptr;
    const double v = std::strtod(s.c_str() + i, &end);
    if (end == s.c_str() + i) return false;
    i = static_cast<std::size_t>(end - s.c_str());
    if (target) found = v;
    return true;
  }
};

}  // namespace

std::optional<double> json_number(const std::string& text, const std::string& path) {
  const auto steps = split_path(path);
  if (!steps || steps->empty()) return std::nullopt;
  Reader r{text};
  std::optional<double> found;
  if (!r.value(*steps, 0, found)) return std::nullopt;
  return found;
}

}  // namespace granum::calibrate
