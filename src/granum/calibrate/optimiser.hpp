// The optimiser's two stages in unit space u in [0, 1]^P (docs/calibration.md, "Optimiser"):
//  - global: a Halton sequence (bases 2, 3, 5, ...) with a Cranley-Patterson random shift drawn
//    from the seed (a randomised low-discrepancy set: Cranley & Patterson
//    (1976), "Randomization of number theoretic methods for multiple integration", SIAM J. Numer.
//    Anal. 13), evaluated N at a time;
//  - local: NLopt's LN_BOBYQA (Powell (2009), "The BOBYQA algorithm for bound constrained
//    optimization without derivatives", Cambridge report DAMTP 2009/NA06) or LN_NELDERMEAD
//    (Nelder & Mead (1965), Comput. J. 7) from the best global points, one NLopt run per start,
//    side by side. BOBYQA needs two or more parameters; with one, Nelder-Mead is used.
// Everything is a function of the seed and of the evaluations' results, so a fixed seed gives the
// same sequence of evaluations (the journal's replay relies on it).
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace granum::calibrate {

// Point k (0-based) of the shifted Halton sequence in P dimensions.
std::vector<double> halton_point(std::uint64_t k, std::size_t dims, std::uint64_t seed);

// f(u) -> J, or nullopt to stop the run (budget, interrupt).
using UnitObjective = std::function<std::optional<double>(const std::vector<double>& u)>;

struct LocalResult {
  std::vector<double> u;
  double objective = 0;
  std::string stop;  // NLopt's reason
};

// One local run from `start` with at most `max_evaluations` calls of f.
LocalResult local_search(const std::string& algorithm, const std::vector<double>& start, double start_objective,
                         int max_evaluations, double xtol, double initial_step, const UnitObjective& f);

}  // namespace granum::calibrate
