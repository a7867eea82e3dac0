#include "granum/calibrate/objective.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/core/error.hpp"

namespace granum::calibrate {

Target make_target(const CalibrationConfig& c) {
  Target t;
  if (c.has_measured) {
    std::vector<Curve> reps;
    for (const auto& f : c.measured.files)
      reps.push_back(read_curve(f, c.measured.x, c.measured.y, true, c.measured.x_factor, c.measured.y_factor));
    t.measured = mean_and_band(reps, c.measured.files);
    const Curve& m = *t.measured;
    t.range_lo = c.range_lo.value_or(m.x.front());
    t.range_hi = c.range_hi.value_or(m.x.back());
    const auto [mn, mx] = std::minmax_element(m.y.begin(), m.y.end());
    t.y_scale = *mx - *mn;
    if (!(t.y_scale > 0))
      throw InputError(fmt::format("{}: the measured y is constant; expected a curve to fit", c.measured.files[0]));
    int inside = 0;
    for (double x : m.x) inside += x >= t.range_lo && x <= t.range_hi;
    if (inside < 2)
      throw InputError(fmt::format("{}: measured.range = [{:g}, {:g}] holds {} measured points; expected at least 2",
                                   c.path, t.range_lo, t.range_hi, inside));
  }
  for (const auto& f : c.features) {
    if (f.target) {
      t.features.push_back(*f.target);
      continue;
    }
    const auto v = curve_feature(*t.measured, f);
    if (!v || *v == 0)
      throw InputError(fmt::format("{}: feature \"{}\" ({}): the measured curve {}; give target = ...", f.where, f.name,
                                   to_string(f.kind), v ? "gives 0, and the error is relative" : "does not have it"));
    t.features.push_back(*v);
  }
  return t;
}

Terms evaluate_objective(const CalibrationConfig& c, const Target& t, const std::optional<Curve>& sim,
                         const std::vector<double>& json_values) {
  Terms r;
  r.features.assign(c.features.size(), NAN);
  r.errors.assign(c.features.size(), NAN);
  r.objective = c.optimiser.failed_objective;
  double j = 0;
  if (t.measured) {
    if (!sim) {
      r.failure = "no simulated curve";
      return r;
    }
    const Curve& m = *t.measured;
    const double a = std::max(t.range_lo, sim->x.front()), b = std::min(t.range_hi, sim->x.back());
    r.coverage = b > a ? (b - a) / (t.range_hi - t.range_lo) : 0;
    double sum = 0;
    int n = 0;
    bool inside = true;
    for (std::size_t k = 0; k < m.x.size(); ++k) {
      if (m.x[k] < t.range_lo || m.x[k] > t.range_hi || m.x[k] < a || m.x[k] > b) continue;
      const double ys = *interpolate(*sim, m.x[k]);
      sum += (ys - m.y[k]) * (ys - m.y[k]);
      ++n;
      if (m.has_band() && (ys < m.lo[k] || ys > m.hi[k])) inside = false;
    }
    if (r.coverage < c.min_coverage || n < 2) {
      r.failure = fmt::format(
          "the simulated curve covers {:.0f} % of the compared range [{:g}, {:g}] ({} points); "
          "expected at least {:.0f} %",
          100 * r.coverage, t.range_lo, t.range_hi, n, 100 * c.min_coverage);
      return r;
    }
    r.nrms = std::sqrt(sum / n) / t.y_scale;
    r.within_band = m.has_band() && inside;
    j += c.curve_weight * r.nrms * r.nrms;
  }
  for (std::size_t i = 0; i < c.features.size(); ++i) {
    const Feature& f = c.features[i];
    double v = NAN;
    if (f.kind == FeatureKind::json) {
      v = i < json_values.size() ? json_values[i] : NAN;
    } else if (sim) {
      v = curve_feature(*sim, f).value_or(NAN);
    }
    r.features[i] = v;
    if (!std::isfinite(v)) {
      r.failure = fmt::format("feature \"{}\" is missing from the run", f.name);
      return r;
    }
    r.errors[i] = (v - t.features[i]) / std::abs(t.features[i]);
    j += f.weight * r.errors[i] * r.errors[i];
  }
  if (!std::isfinite(j)) {
    r.failure = "the objective is not finite";
    return r;
  }
  r.ok = true;
  r.objective = j;
  return r;
}

}  // namespace granum::calibrate
