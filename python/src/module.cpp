// granum._core: the engine for Python. The exceptions map to granum.InputError, BlowUpError and
// FileFormatError (python/granum/_errors.py), which parse the message into fields.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "granum/core/error.hpp"

namespace py = pybind11;

namespace {

// Raises granum._errors.NAME(message): the Python classes, so that `except granum.InputError`
// catches what the engine throws.
void raise_as(const char* name, const char* message) {
  py::object cls = py::module_::import("granum._errors").attr(name);
  PyErr_SetObject(cls.ptr(), cls(message).ptr());
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "granum's engine (C++), behind the Python package granum";
  m.attr("version") = GRANUM_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const granum::InputError& e) {
      raise_as("InputError", e.what());
    } catch (const granum::BlowUpError& e) {
      raise_as("BlowUpError", e.what());
    } catch (const granum::FileFormatError& e) {
      raise_as("FileFormatError", e.what());
    }
  });
  granum::python::bind_case(m);
  granum::python::bind_simulation(m);
}
