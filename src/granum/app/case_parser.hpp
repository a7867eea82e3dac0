// Case file (TOML) -> CaseConfig, validated once (docs/case-file.md).
//
// Every problem is a granum::InputError naming FILE:LINE:COLUMN, the key, the value and what is
// expected: TOML syntax (truncated file, invalid UTF-8), unknown keys (with the nearest valid key),
// wrong types, out-of-range values, missing required keys, names that refer to nothing. Checks
// that need the grains themselves (room between walls, overlaps, the Rayleigh step) are made when
// the case is built (case_builder.hpp).
#pragma once
#include <string>
#include <vector>

#include "granum/app/case_config.hpp"
#include "granum/app/toml_reader.hpp"

namespace granum::app {

// Reads and parses the file at `path`; `overrides` are --set KEY=VALUE strings, applied to the
// TOML tree before validation, so an override is checked exactly like the file.
CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from text already read (restart: the case text stored in the checkpoint).
CaseConfig parse_case(const std::string& text, const std::string& path, const std::vector<std::string>& overrides = {});

// The TOML tree of a case with its overrides applied, not validated (granum.Case.to_toml()).
toml::table case_tree(const std::string& text, const std::string& path, const std::vector<std::string>& overrides);

// Names a wall spec contributes to the simulation, in order (a box gives NAME_xlo ... NAME_zhi,
// less the open faces).
std::vector<std::string> wall_names(const WallSpec& w);

// "a, b, c"
std::string join(const std::vector<std::string>& v);

// `value` of `key` must be one of `names` (things of kind `what`, "[[wall]]"); else an InputError
// at the key, suggesting the nearest name.
void check_ref(const TableReader& r, std::string_view key, const std::string& value,
               const std::vector<std::string>& names, std::string_view what);

}  // namespace granum::app
