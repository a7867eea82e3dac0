// granum._core.Case: a case file through the program's own parser (app/case_parser.hpp), so that
// TOML, --set and Python dicts meet the same keys, checks and messages. A dict becomes TOML text
// (dict_to_toml) that the parser reads; that text is the case's text, kept in its checkpoints.
#include <omp.h>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include "bindings.hpp"
#include "granum/app/case_builder.hpp"
#include "granum/app/case_keys.hpp"
#include "granum/app/key_table.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/check_command.hpp"

namespace granum::python {

namespace {

std::unique_ptr<toml::node> to_node(const py::handle& v, const std::string& key);

toml::table to_table(const py::dict& d, const std::string& path) {
  toml::table t;
  for (auto [k, v] : d) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(fmt::format("{}: keys must be strings, got {}", path.empty() ? "the case" : path,
                                       py::repr(k).cast<std::string>()));
    const std::string key = k.cast<std::string>();
    const std::string full = path.empty() ? key : path + "." + key;
    auto n = to_node(v, full);
    n->visit([&](auto& x) { t.insert_or_assign(key, std::move(x)); });
  }
  return t;
}

// Python value -> TOML node: bool, int, float, str, list/tuple (of values or of dicts: an array of
// tables), dict (a table); numpy scalars through __index__ / __float__.
std::unique_ptr<toml::node> to_node(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return std::make_unique<toml::value<bool>>(v.cast<bool>());
  if (py::isinstance<py::dict>(v)) return std::make_unique<toml::table>(to_table(v.cast<py::dict>(), key));
  if (py::isinstance<py::str>(v)) return std::make_unique<toml::value<std::string>>(v.cast<std::string>());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    auto a = std::make_unique<toml::array>();
    std::size_t k = 0;
    for (const auto& e : v) {
      auto n = to_node(e, fmt::format("{}[{}]", key, ++k));
      n->visit([&](auto& x) { a->push_back(std::move(x)); });
    }
    return a;
  }
  if (py::hasattr(v, "__index__")) {
    try {
      return std::make_unique<toml::value<std::int64_t>>(
          py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr())).cast<std::int64_t>());
    } catch (const py::cast_error&) {
      throw py::value_error(fmt::format("{} = {}: an integer beyond 64 bits", key, py::repr(v).cast<std::string>()));
    }
  }
  if (py::hasattr(v, "__float__")) return std::make_unique<toml::value<double>>(v.cast<double>());
  throw py::type_error(fmt::format("{} = {}: a {} has no TOML form; expected a bool, int, float, str, list or dict",
                                   key, py::repr(v).cast<std::string>(),
                                   py::str(v.get_type().attr("__name__")).cast<std::string>()));
}

std::string toml_text(const toml::table& t) {
  std::ostringstream o;
  o << toml::toml_formatter(t);
  return o.str() + "\n";
}

}  // namespace

void bind_case(py::module_& m) {
  m.def(
      "dict_to_toml", [](const py::dict& d) { return toml_text(to_table(d, "")); }, py::arg("d"),
      "The TOML text of a case given as a dict (tables as dicts, [[arrays]] as lists of dicts).");
  m.def(
      "toml_value",
      [](const py::handle& v) {
        toml::table t;
        to_node(v, "value")->visit([&](auto& x) { t.insert("v", std::move(x)); });
        std::ostringstream o;
        o << toml::toml_formatter(t);
        std::string s = o.str();
        return s.substr(s.find('=') + 2);  // "v = VALUE"
      },
      py::arg("value"), "A value as TOML writes it, for a --set KEY=VALUE override.");

  m.def(
      "key_tables",
      [] {
        py::list out;
        for (const app::KeyTable* t : app::all_key_tables()) {
          py::list keys;
          for (const auto& k : t->keys) {
            py::dict d;
            d["key"] = k.name;
            d["type"] = app::to_string(k.type);
            d["unit"] = k.unit;
            d["range"] = k.range.text();
            d["default"] = k.def ? py::object(py::float_(*k.def)) : py::object(py::none());
            d["default_text"] = k.default_text;
            d["doc"] = k.doc;
            keys.append(d);
          }
          py::dict d;
          d["section"] = t->section;
          d["title"] = t->title;
          d["group"] = t->group;
          d["keys"] = keys;
          d["markdown"] = t->markdown();
          out.append(d);
        }
        return out;
      },
      "Every key table of the case file (app/key_table.hpp), as `granum keys` prints them.");

  py::class_<Case>(m, "Case")
      .def_static(
          "load",
          [](const std::string& path, const std::vector<std::string>& sets) {
            return Case{app::load_case(path, sets)};
          },
          py::arg("path"), py::arg("sets"))
      .def_static(
          "parse",
          [](const std::string& text, const std::string& path, const std::vector<std::string>& sets) {
            return Case{app::parse_case(text, path, sets)};
          },
          py::arg("text"), py::arg("path"), py::arg("sets"))
      .def_property_readonly("path", [](const Case& c) { return c.c.path; })
      .def_property_readonly("name", [](const Case& c) { return c.c.name; })
      .def_property_readonly("text", [](const Case& c) { return c.c.text; })
      .def_property_readonly("overrides", [](const Case& c) { return c.c.overrides; })
      .def_property_readonly("stages",
                             [](const Case& c) {
                               std::vector<std::string> v;
                               for (const auto& s : c.c.stages) v.push_back(s.name);
                               return v;
                             })
      .def(
          "to_toml", [](const Case& c) { return toml_text(app::case_tree(c.c.text, c.c.path, c.c.overrides)); },
          "The case as TOML, its overrides applied.")
      .def(
          "check",
          [](const Case& c) {
            py::gil_scoped_release nogil;
            if (c.c.simulation.threads > 0) omp_set_num_threads(c.c.simulation.threads);
            app::BuildOptions bo;
            bo.granules = false;  // as `granum check`: a granule build is the run's
            app::BuiltCase b = app::build_case(c.c, bo);
            return app::check_report(c.c, b);
          },
          "The report of `granum check`: grains, materials, pair values, the time step, stages, estimate.");
}

}  // namespace granum::python
