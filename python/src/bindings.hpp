// The parts of granum._core (docs/python.md): the case (case.cpp) and the run (simulation.cpp).
#pragma once
#include <pybind11/pybind11.h>

#include "granum/app/case_config.hpp"

namespace granum::python {

namespace py = pybind11;

// A parsed and validated case: the same CaseConfig that `granum run` builds from the file.
struct Case {
  app::CaseConfig c;
};

void bind_case(py::module_& m);
void bind_simulation(py::module_& m);

}  // namespace granum::python
