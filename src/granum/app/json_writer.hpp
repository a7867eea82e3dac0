// JsonWriter: the few lines of JSON output run.json needs (objects, arrays, numbers, strings),
// with commas and escaping handled; numbers as %.17g so that values read back exactly.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace granum::app {

class JsonWriter {
 public:
  JsonWriter& begin_object(std::string_view key = {}) {
    open(key, '{');
    return *this;
  }
  JsonWriter& end_object() {
    close('}');
    return *this;
  }
  JsonWriter& begin_array(std::string_view key = {}) {
    open(key, '[');
    return *this;
  }
  JsonWriter& end_array() {
    close(']');
    return *this;
  }
  JsonWriter& value(std::string_view key, double v) {
    item(key);
    s_ += num(v);
    return *this;
  }
  JsonWriter& value(std::string_view key, std::int64_t v) {
    item(key);
    s_ += std::to_string(v);
    return *this;
  }
  JsonWriter& value(std::string_view key, int v) { return value(key, static_cast<std::int64_t>(v)); }
  JsonWriter& value(std::string_view key, bool v) {
    item(key);
    s_ += v ? "true" : "false";
    return *this;
  }
  JsonWriter& value(std::string_view key, std::string_view v) {
    item(key);
    s_ += quote(v);
    return *this;
  }
  JsonWriter& value(std::string_view key, const char* v) { return value(key, std::string_view(v)); }
  JsonWriter& value(std::string_view key, const std::string& v) { return value(key, std::string_view(v)); }
  JsonWriter& vec(std::string_view key, double x, double y, double z) {
    item(key);
    s_ += fmt::format("[{}, {}, {}]", num(x), num(y), num(z));
    return *this;
  }
  std::string str() const { return s_ + "\n"; }

  static std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : "null"; }
  static std::string quote(std::string_view v) {
    std::string o = "\"";
    for (unsigned char c : v) {
      if (c == '"' || c == '\\') {
        o += '\\';
        o += static_cast<char>(c);
      } else if (c == '\n')
        o += "\\n";
      else if (c == '\t')
        o += "\\t";
      else if (c < 0x20)
        o += fmt::format("\\u{:04x}", c);
      else
        o += static_cast<char>(c);
    }
    return o + "\"";
  }

 private:
  void item(std::string_view key) {
    if (!first_.empty()) {
      if (!first_.back()) s_ += ",";
      first_.back() = false;
      {
        s_ += '\n';
        s_.append(2 * first_.size(), ' ');
      }
    }
    if (!key.empty()) s_ += quote(key) + ": ";
  }
  void open(std::string_view key, char c) {
    item(key);
    s_ += c;
    first_.push_back(true);
  }
  void close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) {
      s_ += '\n';
      s_.append(2 * first_.size(), ' ');
    }
    s_ += c;
  }
  std::string s_;
  std::vector<bool> first_;
};

}  // namespace granum::app
