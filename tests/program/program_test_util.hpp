// Shared by the program tests: the text of the minimal case tests/program/cases/tiny.toml.
#pragma once
#include <fstream>
#include <sstream>
#include <string>

namespace granum::app::test {

inline std::string tiny_case() {
  std::ifstream in(GRANUM_PROGRAM_TEST_DIR "/cases/tiny.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace granum::app::test
