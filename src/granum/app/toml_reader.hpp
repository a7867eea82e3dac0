// TableReader: typed, range-checked access to one TOML table, with the messages users need.
//
// Every error is a granum::InputError of the form
//   FILE:LINE:COLUMN: KEY = VALUE: what is wrong; expected WHAT
// where KEY is the full dotted path (material[2].density). A reader is given the keys its table
// may hold and rejects any other at construction, suggesting the nearest valid one by edit
// distance, so a misspelt optional key never passes silently as its default.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "granum/core/vec3.hpp"

namespace granum::app {

// Allowed interval of a number, for the check and the message ("in (0, 1]").
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::nullopt, true, false}; }
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  static Range closed_open(double a, double b) { return {a, b, false, true}; }
  bool contains(double v) const;
  std::string text() const;  // "> 0", "in (0, 1]", "any number"
};

// "FILE:LINE:COLUMN" of a node; for a value from --set, "--set KEY=VALUE".
std::string where(const toml::source_region& s);
// The value as TOML would print it, shortened.
std::string show(const toml::node& n);
// Optimal-string-alignment edit distance.
int edit_distance(std::string_view a, std::string_view b);
// The nearest of `options` to `s` when it is close enough to be a likely typo, else "".
std::string nearest(std::string_view s, const std::vector<std::string>& options);

struct KeyTable;
struct KeySpec;

class TableReader {
 public:
  // `path` is the dotted prefix of the table's keys ("simulation", "material[2]").
  TableReader(const toml::table& t, std::string path, std::vector<std::string> allowed);
  // The allowed keys, their ranges, units and defaults from the section's key table
  // (key_table.hpp); the accessors below without a Range take them from it.
  TableReader(const toml::table& t, std::string path, const KeyTable& keys);
  // A table whose keys several key tables declare (a section and its variant: a [[wall]] and its
  // type's geometry); a key is looked up in them in order. `allowed` (default: every key of the
  // tables) is what the table may hold.
  TableReader(const toml::table& t, std::string path, std::vector<const KeyTable*> tables,
              std::vector<std::string> allowed = {});

  const toml::table& table() const { return t_; }
  const std::string& path() const { return path_; }
  std::string here() const { return where(t_.source()); }
  std::string key_path(std::string_view key) const;
  bool has(std::string_view key) const { return t_.contains(key); }
  const toml::node* node(std::string_view key) const { return t_.get(key); }

  real_t number(std::string_view key, Range r, std::string_view unit) const;
  std::optional<real_t> opt_number(std::string_view key, Range r, std::string_view unit) const;
  real_t number_or(std::string_view key, real_t def, Range r, std::string_view unit) const {
    return opt_number(key, r, unit).value_or(def);
  }
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  // A list of numbers, each in `r`, at least `min_count` of them; absent: empty.
  std::vector<real_t> number_list(std::string_view key, Range r, std::string_view unit,
                                  std::size_t min_count = 0) const;

  // From the key table (a reader made with one; std::logic_error for an undeclared key).
  const std::string& unit_of(std::string_view key) const;
  real_t number(std::string_view key) const;
  std::optional<real_t> opt_number(std::string_view key) const;
  real_t number_or_default(std::string_view key) const;  // the table's default when absent
  std::int64_t integer_or_default(std::string_view key) const;
  std::optional<std::int64_t> opt_integer(std::string_view key) const;
  std::vector<real_t> number_list(std::string_view key, std::size_t min_count = 0) const;
  Vec3 vec3(std::string_view key) const;
  std::optional<Vec3> opt_vec3(std::string_view key) const;
  std::optional<std::int64_t> opt_integer(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  bool boolean_or(std::string_view key, bool def) const;
  std::string string(std::string_view key) const;
  std::optional<std::string> opt_string(std::string_view key) const;
  // A string that must be one of `options` (suggests the nearest on a typo).
  std::string choice(std::string_view key, const std::vector<std::string>& options) const;
  std::optional<std::string> opt_choice(std::string_view key, const std::vector<std::string>& options) const;
  Vec3 vec3(std::string_view key, std::string_view unit) const;
  std::optional<Vec3> opt_vec3(std::string_view key, std::string_view unit) const;
  std::vector<std::string> string_list(std::string_view key) const;  // absent: empty
  std::optional<TableReader> opt_table(std::string_view key, std::vector<std::string> allowed) const;
  // A sub-table read through its key tables (the keys of `tables[0]` name the example).
  std::optional<TableReader> opt_table(std::string_view key, std::vector<const KeyTable*> tables,
                                       std::vector<std::string> allowed = {}) const;

  // Exactly one of `keys` must be present; returns its index.
  int exactly_one(const std::vector<std::string>& keys) const;
  // At most one; -1 when none.
  int at_most_one(const std::vector<std::string>& keys) const;

  const KeySpec& spec(std::string_view key) const;

  [[noreturn]] void fail_missing(std::string_view key, std::string_view expected) const;
  [[noreturn]] void fail(std::string_view key, std::string_view problem) const;  // at the key's value
  [[noreturn]] void fail_here(std::string_view problem) const;                   // at the table

 private:
  const toml::node& require(std::string_view key, std::string_view expected) const;
  [[noreturn]] void bad_type(std::string_view key, const toml::node& n, std::string_view expected) const;
  real_t to_number(std::string_view key, const toml::node& n, Range r, std::string_view unit) const;

  const toml::table& t_;
  std::string path_;
  std::vector<const KeyTable*> keys_;
};

// Number of a node as a real; nullopt when it is neither an integer nor a float.
std::optional<double> as_real(const toml::node& n);

}  // namespace granum::app
