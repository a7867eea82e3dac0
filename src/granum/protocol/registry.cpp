// Every lab test granum knows: one line each. A new test is a folder under protocol/ and a line
// here (ARCHITECTURE.md, "Adding a lab test").
#include "granum/protocol/crush/crush_module.hpp"
#include "granum/protocol/lab_test.hpp"
#include "granum/protocol/oedometer/oedometer_module.hpp"

namespace granum::protocol {

const std::vector<LabTestModule>& lab_tests() {
  static const std::vector<LabTestModule> modules{
      {"oedometer", &oedometer_keys, &parse_oedometer},
      {"crush", &crush_keys, &parse_crush},
  };
  return modules;
}

}  // namespace granum::protocol
