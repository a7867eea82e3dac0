// The [bonds] section's key table and reader, and the bonds' creation at a stage start.
#include "granum/app/bond_section.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granum/app/case_parser.hpp"
#include "granum/core/error.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::app {

const KeyTable& bond_keys() {
  static const KeyTable t{
      "bonds",
      "[bonds]",
      {
          {"normal_stiffness",
           KeyType::number,
           "Pa/m",
           Range::positive(),
           {},
           "required",
           "kb_n, normal stiffness per unit area; bond modulus E_b = kb_n (R_i + R_j)"},
          {"shear_stiffness",
           KeyType::number,
           "Pa/m",
           Range::positive(),
           {},
           "required",
           "kb_s, shear stiffness per unit area (kb_n / kappa_b)"},
          {"radius_multiplier", KeyType::number, "-", Range::positive(), 1.0, "",
           "lambda: bond radius Rb = lambda min(R_i, R_j)"},
          {"tensile_strength",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "required",
           "sigma_c, the mean tensile strength"},
          {"shear_strength",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "required",
           "tau_c, the mean shear strength"},
          {"strength_distribution",
           KeyType::string,
           "",
           {},
           {},
           "constant",
           "per-bond strengths: constant, normal or weibull (drawn from the seed and the id pair)"},
          {"strength_cov",
           KeyType::number,
           "-",
           Range::non_negative(),
           {},
           "required for normal",
           "normal: standard deviation / mean of both strengths"},
          {"weibull_modulus",
           KeyType::number,
           "-",
           Range::positive(),
           {},
           "required for weibull",
           "weibull: shape m of both strengths (the mean stays the given strength)"},
          {"criterion",
           KeyType::string,
           "",
           {},
           {},
           "tension_shear",
           "breakage: tension_shear (sigma >= sigma_c or tau >= tau_c) or combined (sigma/sigma_c + tau/tau_c >= 1)"},
          {"gap_tolerance", KeyType::number, "m", Range::non_negative(), 0.0, "",
           "pairs with a surface gap up to this are bonded (touching and overlapping pairs too)"},
          {"at_stage",
           KeyType::string,
           "",
           {},
           {},
           "the first stage",
           "the bonds are created at the start of this [[stage]]"},
      }};
  return t;
}

std::optional<BondSpec> read_bond_section(const toml::table& root, std::uint64_t seed,
                                          const std::vector<std::string>& stage_names, const std::string& first_stage) {
  const toml::node* n = root.get("bonds");
  if (!n) return std::nullopt;
  if (!n->as_table()) throw InputError(fmt::format("{}: 'bonds' must be a table, written [bonds]", where(n->source())));
  const TableReader r(*n->as_table(), "bonds", bond_keys());
  BondSpec b;
  b.where = r.here();
  b.params.kn = r.number("normal_stiffness");
  b.params.ks = r.number("shear_stiffness");
  b.params.lambda = r.number_or_default("radius_multiplier");
  const real_t sigma_c = r.number("tensile_strength");
  const real_t tau_c = r.number("shear_strength");
  const std::string dist =
      r.opt_choice("strength_distribution", {"constant", "normal", "weibull"}).value_or("constant");
  sim::StrengthKind kind = sim::StrengthKind::constant;
  real_t spread_t = 0, spread_s = 0;
  if (dist == "normal") {
    kind = sim::StrengthKind::normal;
    if (!r.has("strength_cov"))
      r.fail_missing("strength_cov", "the coefficient of variation (standard deviation / mean, >= 0) of the strengths");
    const real_t cov = r.number("strength_cov");
    spread_t = cov * sigma_c;
    spread_s = cov * tau_c;
  } else if (dist == "weibull") {
    kind = sim::StrengthKind::weibull;
    if (!r.has("weibull_modulus")) r.fail_missing("weibull_modulus", "the Weibull shape m (> 0) of the strengths");
    spread_t = spread_s = r.number("weibull_modulus");
  }
  if (dist != "normal" && r.has("strength_cov"))
    r.fail("strength_cov", "applies only to strength_distribution = \"normal\"");
  if (dist != "weibull" && r.has("weibull_modulus"))
    r.fail("weibull_modulus", "applies only to strength_distribution = \"weibull\"");
  b.params.tensile = {kind, sigma_c, spread_t};
  b.params.shear = {kind, tau_c, spread_s};
  const std::string crit = r.opt_choice("criterion", {"tension_shear", "combined"}).value_or("tension_shear");
  b.params.criterion =
      crit == "combined" ? contact::bond::Criterion::combined : contact::bond::Criterion::tension_shear;
  b.params.seed = seed;
  b.gap_tolerance = r.number_or_default("gap_tolerance");
  b.at_stage = r.opt_string("at_stage").value_or(first_stage);
  check_ref(r, "at_stage", b.at_stage, stage_names, "[[stage]]");
  try {
    sim::validate(b.params);
  } catch (const std::invalid_argument& e) {
    r.fail_here(e.what());
  }
  return b;
}

std::int64_t create_stage_bonds(const std::optional<BondSpec>& spec, sim::Simulation& sim, const std::string& stage) {
  if (!spec || spec->at_stage != stage) return -1;
  return sim.create_bonds(spec->params, spec->gap_tolerance);
}

real_t bond_step(const sim::BondParams& p, real_t r, real_t rho) {
  const real_t m = rho * 4.0 / 3.0 * pi * r * r * r;
  const real_t rb = p.lambda * r;
  return std::sqrt(m / (p.kn * pi * rb * rb));
}

std::string bond_series_header() {
  return ",bonds_intact [-],bonds_broken_tension [-],bonds_broken_shear [-],bond_energy [J]";
}

std::string bond_series_columns(const sim::Simulation& sim) {
  const sim::BondCounts c = sim.bond_counts();
  return fmt::format(",{},{},{},{:.10g}", c.intact, c.tension, c.shear, sim.bond_energy());
}

}  // namespace granum::app
