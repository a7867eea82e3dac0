// The readers of the case file's sections ([simulation], [[material]], [output], ...): one TOML
// table in, one config struct out, every problem an InputError at its key (case_parser.hpp puts
// them together). [[wall]], [[particles]] and [[stage]] have readers of their own
// (wall_reader.cpp, particles_reader.cpp, stage_reader.cpp).
#include "granum/app/section_readers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "granum/app/case_parser.hpp"
#include "granum/core/error.hpp"

namespace granum::app::readers {

void read_simulation(const TableReader& r, SimulationSpec& s) {
  const int which = r.exactly_one({"dt", "dt_rayleigh_fraction"});
  if (which == 0)
    s.dt = r.number("dt");
  else
    s.dt_rayleigh_fraction = r.number("dt_rayleigh_fraction");
  s.where_dt = where(r.node(which == 0 ? "dt" : "dt_rayleigh_fraction")->source());
  if (auto g = r.opt_vec3("gravity")) s.gravity = *g;
  s.skin = r.number_or_default("skin");
  s.local_damping = r.number_or_default("local_damping");
  s.max_overlap = r.number_or_default("max_overlap");
  if (auto v = r.opt_integer("seed", 0, INT64_MAX)) s.seed = static_cast<std::uint64_t>(*v);
  s.threads = static_cast<int>(r.integer_or_default("threads"));
}

void read_domain(const TableReader& r, CaseConfig& c) {
  c.has_domain = true;
  c.domain.lo = r.vec3("lo");
  c.domain.hi = r.vec3("hi");
  c.where_domain = where(r.node("hi")->source());
  for (int a = 0; a < 3; ++a)
    if (!(c.domain.hi[a] > c.domain.lo[a]))
      r.fail("hi", fmt::format("must exceed lo along every axis (axis {} is not)", "xyz"[a]));
  if (const toml::node* n = r.node("periodic")) {
    const auto* a = n->as_array();
    const std::string exp = "an array of 3 booleans, e.g. [true, true, false]";
    if (!a || a->size() != 3) r.fail("periodic", "expected " + exp);
    for (int k = 0; k < 3; ++k) {
      const auto* b = a->get(static_cast<std::size_t>(k))->as_boolean();
      if (!b) r.fail("periodic", "expected " + exp);
      c.domain.periodic[k] = b->get();
    }
  }
}

void read_contact(const TableReader& r, CaseConfig& c) {
  c.preset = r.choice("preset", contact::preset_names());
  c.law = contact::ContactLawConfig::preset(c.preset);
  if (auto s = r.opt_choice("normal", contact::normal_names())) c.law.normal = contact::parse_normal(*s);
  if (auto s = r.opt_choice("damping", contact::damping_names())) c.law.damping = contact::parse_damping(*s);
  if (auto s = r.opt_choice("tangential", contact::tangential_names()))
    c.law.tangential = contact::parse_tangential(*s);
  if (auto s = r.opt_choice("rolling", contact::rolling_names())) c.law.rolling = contact::parse_rolling(*s);
  c.law.limit_damping = r.boolean_or("limit_damping", c.law.limit_damping);
}

MaterialSpec read_material(const TableReader& r) {
  MaterialSpec s;
  s.where = r.here();
  state::Material& m = s.m;
  m.name = r.string("name");
  if (m.name.empty()) r.fail("name", "expected a non-empty name");
  m.rigid = r.boolean_or("rigid", false);
  if (m.rigid) {
    // a rigid body drops out of E* and G*; its elastic constants are accepted but unused
    m.density = r.opt_number("density").value_or(0);
    m.E = r.opt_number("youngs_modulus").value_or(1);
    m.nu = r.opt_number("poisson_ratio").value_or(0);
  } else {
    m.density = r.number("density");
    m.E = r.number("youngs_modulus");
    m.nu = r.number("poisson_ratio");
  }
  m.G = r.opt_number("shear_modulus").value_or(0);
  m.e_n = r.number("restitution");
  m.mu = r.number("friction");
  m.mu_roll = r.number_or_default("rolling_friction");
  m.k_n = r.opt_number("k_n").value_or(0);
  m.k_t = r.opt_number("k_t").value_or(0);
  m.kappa = r.number_or_default("kappa");
  m.eta_roll = r.number_or_default("eta_roll");
  return s;
}

PairSpec read_pair(const TableReader& r) {
  PairSpec s;
  s.where = r.here();
  s.o.a = r.string("a");
  s.o.b = r.string("b");
  s.o.e_n = r.opt_number("restitution");
  s.o.mu = r.opt_number("friction");
  s.o.mu_roll = r.opt_number("rolling_friction");
  s.o.k_n = r.opt_number("k_n");
  s.o.k_t = r.opt_number("k_t");
  return s;
}

OutputSpec read_output(const TableReader& r) {
  OutputSpec o;
  o.dir = r.opt_string("dir").value_or("");
  r.at_most_one({"series_every", "series_steps"});
  r.at_most_one({"vtk_every", "vtk_steps"});
  o.series_every = r.opt_number("series_every");
  o.series_steps = r.opt_integer("series_steps");
  o.vtk = r.boolean_or("vtk", true);
  o.vtk_every = r.opt_number("vtk_every");
  o.vtk_steps = r.opt_integer("vtk_steps");
  o.vtk_contacts = r.boolean_or("vtk_contacts", false);
  o.vtk_binary = r.boolean_or("vtk_binary", false);
  o.checkpoint_every = r.opt_number("checkpoint_every");
  o.checkpoint_steps = r.opt_integer("checkpoint_steps");
  o.checkpoint_keep = static_cast<int>(r.integer_or_default("checkpoint_keep"));
  o.progress_every = r.number_or_default("progress_every");
  return o;
}

}  // namespace granum::app::readers
