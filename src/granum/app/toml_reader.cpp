#include "granum/app/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "granum/app/key_table.hpp"
#include "granum/core/error.hpp"

namespace granum::app {

bool Range::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::text() const {
  if (lo && hi) return fmt::format("in {}{:g}, {:g}{}", lo_open ? '(' : '[', *lo, *hi, hi_open ? ')' : ']');
  if (lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", *lo);
  if (hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", *hi);
  return "any finite number";
}

std::string where(const toml::source_region& s) {
  const std::string path = s.path ? *s.path : std::string("<case>");
  if (path.rfind("--set", 0) == 0) return path;
  if (s.begin.line == 0) return path;
  return fmt::format("{}:{}:{}", path, s.begin.line, s.begin.column);
}

std::string show(const toml::node& n) {
  std::ostringstream o;
  if (n.is_table()) {
    o << "{ ... }";
  } else if (const auto* a = n.as_array()) {
    o << "[";
    for (std::size_t k = 0; k < a->size(); ++k) o << (k ? ", " : "") << show(*a->get(k));
    o << "]";
  } else if (const auto* f = n.as_floating_point()) {
    o << fmt::format("{}", f->get());  // shortest form that reads back, as the user wrote it
  } else {
    n.visit([&](const auto& v) { o << v; });
  }
  std::string s = o.str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

static std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "nothing";
  }
}

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string nearest(std::string_view s, const std::vector<std::string>& options) {
  std::string best;
  int bd = 1 << 30;
  for (const auto& o : options) {
    const int dd = edit_distance(s, o);
    if (dd < bd) {
      bd = dd;
      best = o;
    }
  }
  // a typo: a few edits, fewer than half the word
  const int limit = std::max(2, static_cast<int>(s.size()) / 3);
  return bd <= limit && bd < static_cast<int>(std::max(s.size(), best.size())) ? best : std::string();
}

static std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::optional<double> as_real(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

TableReader::TableReader(const toml::table& t, std::string path, std::vector<std::string> allowed)
    : t_(t), path_(std::move(path)) {
  for (auto&& [k, v] : t_) {
    if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
    const std::string near = nearest(k.str(), allowed);
    const std::string loc = where(k.source().begin.line ? k.source() : v.source());
    if (!near.empty())
      throw InputError(fmt::format("{}: unknown key '{}'; did you mean '{}'? (valid keys here: {})", loc,
                                   key_path(k.str()), key_path(near), join(allowed)));
    throw InputError(fmt::format("{}: unknown key '{}'; valid keys here: {}", loc, key_path(k.str()), join(allowed)));
  }
}

TableReader::TableReader(const toml::table& t, std::string path, const KeyTable& keys)
    : TableReader(t, std::move(path), keys.names()) {
  keys_ = {&keys};
}

static std::vector<std::string> names_of(const std::vector<const KeyTable*>& tables) {
  std::vector<std::string> out;
  for (const KeyTable* k : tables)
    for (const auto& n : k->names())
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

TableReader::TableReader(const toml::table& t, std::string path, std::vector<const KeyTable*> tables,
                         std::vector<std::string> allowed)
    : TableReader(t, std::move(path), allowed.empty() ? names_of(tables) : std::move(allowed)) {
  keys_ = std::move(tables);
}

const KeySpec& TableReader::spec(std::string_view key) const {
  if (keys_.empty()) throw std::logic_error(fmt::format("[{}] was read without its key table", path_));
  for (const KeyTable* k : keys_)
    for (const auto& s : k->keys)
      if (s.name == key) return s;
  return keys_.front()->at(key);  // throws, naming the key
}

const std::string& TableReader::unit_of(std::string_view key) const { return spec(key).unit; }

real_t TableReader::number(std::string_view key) const {
  const KeySpec& k = spec(key);
  return number(key, k.range, k.unit);
}

std::optional<real_t> TableReader::opt_number(std::string_view key) const {
  const KeySpec& k = spec(key);
  return opt_number(key, k.range, k.unit);
}

real_t TableReader::number_or_default(std::string_view key) const {
  const KeySpec& k = spec(key);
  if (auto v = opt_number(key, k.range, k.unit)) return *v;
  if (!k.def) throw std::logic_error(fmt::format("key '{}' has no numeric default in its key table", k.name));
  return *k.def;
}

std::optional<std::int64_t> TableReader::opt_integer(std::string_view key) const {
  const KeySpec& k = spec(key);
  return opt_integer(key, static_cast<std::int64_t>(k.range.lo.value_or(-9e15)),
                     static_cast<std::int64_t>(k.range.hi.value_or(9e15)));
}

std::int64_t TableReader::integer_or_default(std::string_view key) const {
  const KeySpec& k = spec(key);
  if (auto v = opt_integer(key)) return *v;
  if (!k.def) throw std::logic_error(fmt::format("key '{}' has no numeric default in its key table", k.name));
  return static_cast<std::int64_t>(*k.def);
}

Vec3 TableReader::vec3(std::string_view key) const { return vec3(key, spec(key).unit); }

std::optional<Vec3> TableReader::opt_vec3(std::string_view key) const { return opt_vec3(key, spec(key).unit); }

std::vector<real_t> TableReader::number_list(std::string_view key, std::size_t min_count) const {
  const KeySpec& k = spec(key);
  return number_list(key, k.range, k.unit, min_count);
}

std::vector<real_t> TableReader::number_list(std::string_view key, Range range, std::string_view unit,
                                             std::size_t min_count) const {
  std::vector<real_t> out;
  const toml::node* n = t_.get(key);
  if (!n) return out;
  const auto* a = n->as_array();
  const std::string exp =
      fmt::format("an array of at least {} numbers {} [{}]", std::max<std::size_t>(min_count, 1), range.text(), unit);
  if (!a || a->size() < min_count) fail(key, "expected " + exp);
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto v = as_real(*a->get(k));
    if (!v || !std::isfinite(*v) || !range.contains(*v))
      fail(key, fmt::format("element {} is not valid; expected {}", k + 1, exp));
    out.push_back(*v);
  }
  return out;
}

std::string TableReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TableReader::fail_missing(std::string_view key, std::string_view expected) const {
  throw InputError(fmt::format("{}: missing required key '{}' in [{}]; expected {}", here(), key_path(key),
                               path_.empty() ? "top level" : path_, expected));
}

void TableReader::fail(std::string_view key, std::string_view problem) const {
  const toml::node* n = t_.get(key);
  if (!n) throw InputError(fmt::format("{}: '{}': {}", here(), key_path(key), problem));
  throw InputError(fmt::format("{}: {} = {}: {}", where(n->source()), key_path(key), show(*n), problem));
}

void TableReader::fail_here(std::string_view problem) const {
  throw InputError(fmt::format("{}: [{}]: {}", here(), path_, problem));
}

const toml::node& TableReader::require(std::string_view key, std::string_view expected) const {
  const toml::node* n = t_.get(key);
  if (!n) fail_missing(key, expected);
  return *n;
}

void TableReader::bad_type(std::string_view key, const toml::node& n, std::string_view expected) const {
  throw InputError(
      fmt::format("{}: {} = {} is {}; expected {}", where(n.source()), key_path(key), show(n), type_name(n), expected));
}

static std::string number_expectation(Range r, std::string_view unit) {
  return fmt::format("a number {}{}", r.text(), unit.empty() ? "" : fmt::format(" [{}]", unit));
}

real_t TableReader::to_number(std::string_view key, const toml::node& n, Range r, std::string_view unit) const {
  const auto v = as_real(n);
  if (!v) bad_type(key, n, number_expectation(r, unit));
  if (!std::isfinite(*v))
    throw InputError(fmt::format("{}: {} = {} is not finite; expected {}", where(n.source()), key_path(key), show(n),
                                 number_expectation(r, unit)));
  if (!r.contains(*v))
    throw InputError(fmt::format("{}: {} = {} is out of range; expected {}", where(n.source()), key_path(key), show(n),
                                 number_expectation(r, unit)));
  return *v;
}

real_t TableReader::number(std::string_view key, Range r, std::string_view unit) const {
  return to_number(key, require(key, number_expectation(r, unit)), r, unit);
}

std::optional<real_t> TableReader::opt_number(std::string_view key, Range r, std::string_view unit) const {
  const toml::node* n = t_.get(key);
  if (!n) return std::nullopt;
  return to_number(key, *n, r, unit);
}

std::optional<std::int64_t> TableReader::opt_integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  const toml::node* n = t_.get(key);
  if (!n) return std::nullopt;
  const std::string exp = fmt::format("an integer in [{}, {}]", lo, hi);
  std::int64_t v = 0;
  if (const auto* i = n->as_integer()) {
    v = i->get();
  } else if (const auto* f = n->as_floating_point();
             f && std::isfinite(f->get()) && f->get() == std::floor(f->get()) && std::fabs(f->get()) < 9e15) {
    v = static_cast<std::int64_t>(f->get());  // 1e6 is a natural way to write a step count
  } else {
    bad_type(key, *n, exp);
  }
  if (v < lo || v > hi)
    throw InputError(
        fmt::format("{}: {} = {} is out of range; expected {}", where(n->source()), key_path(key), show(*n), exp));
  return v;
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  require(key, fmt::format("an integer in [{}, {}]", lo, hi));
  return *opt_integer(key, lo, hi);
}

bool TableReader::boolean_or(std::string_view key, bool def) const {
  const toml::node* n = t_.get(key);
  if (!n) return def;
  if (const auto* b = n->as_boolean()) return b->get();
  bad_type(key, *n, "true or false");
}

std::optional<std::string> TableReader::opt_string(std::string_view key) const {
  const toml::node* n = t_.get(key);
  if (!n) return std::nullopt;
  if (const auto* s = n->as_string()) return s->get();
  bad_type(key, *n, "a string in quotes");
}

std::string TableReader::string(std::string_view key) const {
  require(key, "a string in quotes");
  return *opt_string(key);
}

std::optional<std::string> TableReader::opt_choice(std::string_view key,
                                                   const std::vector<std::string>& options) const {
  const auto s = opt_string(key);
  if (!s) return s;
  if (std::find(options.begin(), options.end(), *s) != options.end()) return s;
  const std::string near = nearest(*s, options);
  fail(key, fmt::format("unknown value{}; expected one of: {}",
                        near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near), join(options)));
}

std::string TableReader::choice(std::string_view key, const std::vector<std::string>& options) const {
  require(key, "one of: " + join(options));
  return *opt_choice(key, options);
}

std::optional<Vec3> TableReader::opt_vec3(std::string_view key, std::string_view unit) const {
  const toml::node* n = t_.get(key);
  if (!n) return std::nullopt;
  const std::string exp = fmt::format("an array of 3 numbers [{}], e.g. [0, 0, -9.81]", unit);
  const auto* a = n->as_array();
  if (!a) bad_type(key, *n, exp);
  if (a->size() != 3)
    throw InputError(fmt::format("{}: {} = {} has {} elements; expected {}", where(n->source()), key_path(key),
                                 show(*n), a->size(), exp));
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    const auto x = as_real(*a->get(static_cast<std::size_t>(k)));
    if (!x || !std::isfinite(*x))
      throw InputError(fmt::format("{}: {} = {}: element {} is not a finite number; expected {}", where(n->source()),
                                   key_path(key), show(*n), k + 1, exp));
    v[k] = *x;
  }
  return v;
}

Vec3 TableReader::vec3(std::string_view key, std::string_view unit) const {
  require(key, fmt::format("an array of 3 numbers [{}]", unit));
  return *opt_vec3(key, unit);
}

std::vector<std::string> TableReader::string_list(std::string_view key) const {
  std::vector<std::string> out;
  const toml::node* n = t_.get(key);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a) bad_type(key, *n, "an array of strings, e.g. [\"a\", \"b\"]");
  for (const auto& e : *a) {
    const auto* s = e.as_string();
    if (!s) bad_type(key, *n, "an array of strings, e.g. [\"a\", \"b\"]");
    out.push_back(s->get());
  }
  return out;
}

std::optional<TableReader> TableReader::opt_table(std::string_view key, std::vector<std::string> allowed) const {
  const toml::node* n = t_.get(key);
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  if (!t)
    bad_type(key, *n, "a table, e.g. " + std::string(key) + " = { " + (allowed.empty() ? "" : allowed[0]) + " = ... }");
  return TableReader(*t, key_path(key), std::move(allowed));
}

std::optional<TableReader> TableReader::opt_table(std::string_view key, std::vector<const KeyTable*> tables,
                                                  std::vector<std::string> allowed) const {
  const toml::node* n = t_.get(key);
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  const std::string first = tables.empty() || tables[0]->keys.empty() ? "" : tables[0]->keys[0].name;
  if (!t) bad_type(key, *n, "a table, e.g. " + std::string(key) + " = { " + first + " = ... }");
  return TableReader(*t, key_path(key), std::move(tables), std::move(allowed));
}

int TableReader::exactly_one(const std::vector<std::string>& keys) const {
  const int k = at_most_one(keys);
  if (k < 0) throw InputError(fmt::format("{}: [{}] needs exactly one of: {}", here(), path_, join(keys)));
  return k;
}

int TableReader::at_most_one(const std::vector<std::string>& keys) const {
  int found = -1;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (!t_.contains(keys[k])) continue;
    if (found >= 0)
      fail(keys[k], fmt::format("'{}' and '{}' exclude each other; give only one of: {}",
                                key_path(keys[static_cast<std::size_t>(found)]), key_path(keys[k]), join(keys)));
    found = static_cast<int>(k);
  }
  return found;
}

}  // namespace granum::app
