#include "granum/calibrate/optimiser.hpp"

#include <algorithm>
#include <cmath>

#include <nlopt.hpp>

namespace granum::calibrate {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double radical_inverse(std::uint64_t k, std::uint64_t base) {
  double inv = 1.0 / static_cast<double>(base), f = inv, r = 0;
  while (k > 0) {
    r += f * static_cast<double>(k % base);
    k /= base;
    f *= inv;
  }
  return r;
}

constexpr std::uint64_t primes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31,  37,  41,  43,  47,
                                    53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113};

struct Ctx {
  const UnitObjective* f;
  int calls = 0;
  int max_calls = 0;
  nlopt::opt* opt = nullptr;
  double best = INFINITY;
  std::vector<double> best_u;
};

double trampoline(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  Ctx& c = *static_cast<Ctx*>(data);
  if (c.calls >= c.max_calls) {
    c.opt->force_stop();
    return c.best;
  }
  ++c.calls;
  const auto j = (*c.f)(u);
  if (!j) {
    c.opt->force_stop();
    return c.best;
  }
  if (*j < c.best) {
    c.best = *j;
    c.best_u = u;
  }
  return *j;
}

}  // namespace

std::vector<double> halton_point(std::uint64_t k, std::size_t dims, std::uint64_t seed) {
  std::vector<double> u(dims);
  for (std::size_t d = 0; d < dims; ++d) {
    // the shift of dimension d: 53 random bits from (seed, d)
    const double shift =
        static_cast<double>(splitmix64(seed * 0x100000001b3ull + d) >> 11) * (1.0 / 9007199254740992.0);
    const std::uint64_t base = d < std::size(primes) ? primes[d] : primes[d % std::size(primes)] + 2 * d;
    double v = radical_inverse(k + 1, base) + shift;
    if (v >= 1) v -= 1;
    u[d] = v;
  }
  return u;
}

LocalResult local_search(const std::string& algorithm, const std::vector<double>& start, double start_objective,
                         int max_evaluations, double xtol, double initial_step, const UnitObjective& f) {
  const unsigned n = static_cast<unsigned>(start.size());
  const nlopt::algorithm a = algorithm == "bobyqa" && n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD;
  nlopt::opt opt(a, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_xtol_abs(xtol);
  opt.set_maxeval(max_evaluations + 1);  // the trampoline stops at max_evaluations
  // the first step, kept inside the box (BOBYQA wants its first points within the bounds)
  std::vector<double> step(n);
  for (unsigned d = 0; d < n; ++d) step[d] = std::max(1e-6, std::min(initial_step, std::max(start[d], 1.0 - start[d])));
  opt.set_initial_step(step);
  Ctx c{&f, 0, max_evaluations, &opt, start_objective, start};
  opt.set_min_objective(trampoline, &c);
  std::vector<double> x = start;
  double fx = start_objective;
  LocalResult r;
  try {
    const nlopt::result res = opt.optimize(x, fx);
    r.stop = res == nlopt::XTOL_REACHED      ? "xtol"
             : res == nlopt::MAXEVAL_REACHED ? "max_evaluations"
             : res == nlopt::FTOL_REACHED    ? "ftol"
             : res == nlopt::SUCCESS         ? "converged"
                                             : "nlopt result " + std::to_string(res);
  } catch (const nlopt::forced_stop&) {
    r.stop = c.calls >= c.max_calls ? "max_evaluations" : "stopped";
  } catch (const std::exception& e) {
    r.stop = std::string("nlopt: ") + e.what();
  }
  r.u = c.best_u;
  r.objective = c.best;
  return r;
}

}  // namespace granum::calibrate
