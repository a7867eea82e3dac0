// KeyTable: every key of one case-file section declared once, with its type, unit, allowed range,
// default and meaning. The section's reader takes the allowed keys, ranges and defaults from it,
// `--set` is checked by the same reader, and `granum keys` prints the tables that
// docs/case-file.md carries (a test keeps the two equal), so none of them can drift. A Python API
// fills the same config structs from the same tables.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granum/app/toml_reader.hpp"

namespace granum::app {

enum class KeyType {
  number,
  integer,
  boolean,
  string,
  number_list,
  string_list,
  vec3,
  table,
  integer_triple,  // [nx, ny, nz]
  vec3_list,       // [[x, y, z], ...]
  table_list,      // [{ ... }, ...]
};

struct KeySpec {
  std::string name;
  KeyType type = KeyType::number;
  std::string unit;           // SI unit; "-" dimensionless; "" not a quantity
  Range range;                // numbers, integers and list elements
  std::optional<double> def;  // numeric default; nullopt: required or given in default_text
  std::string default_text;   // docs: "required", "0.01 x the largest load", "none"
  std::string doc;            // one line
};

struct KeyTable {
  std::string section;  // "oedometer", "simulation", "output", "track", "wall_servo"
  std::string title;    // "[oedometer]", "[[track]]", "servo = { ... } of a [[wall]]"
  std::vector<KeySpec> keys;
  // A variant or sub-table of a section (a wall type, a servo, a particle source kind): the
  // section it belongs to, which `granum keys SECTION` prints with it; empty for a section.
  std::string group = {};

  std::vector<std::string> names() const;
  const KeySpec& at(std::string_view key) const;  // std::logic_error for an undeclared key
  // The docs table: | key | type | unit | range | default | meaning |
  std::string markdown() const;
};

std::string to_string(KeyType t);

}  // namespace granum::app
