// What a plate compression of a granule gives (docs/crush.md): the
// breakage point, the Hertz fit of the elastic start, the strengths, and the fragments left by
// the intact bonds. Pure functions of the recorded curve and of a bond list, so that each is
// tested on constructed input with a known answer (tests/unit/crush_analysis_test.cpp).
//
// Breakage (F_B, s_B): walk the curve in order keeping the running maximum M of F and its row p;
// once M >= f_min, the first row j with F_j <= (1 - breakage_drop) M is the breakage drop, and
// F_B = M = F_p, s_B = s_p (the first peak of at least f_min that is followed by a relative drop of
// breakage_drop before any higher force). f_min (a fraction of the largest force of the test)
// keeps the seating of the first contacts, whose small forces rise and fall, from counting as a
// breakage. No such row: no breakage.
//
// Hertz fit: a sphere of diameter d between two rigid plates has two Hertz contacts with
// R* = d/2 and overlap s/2 each, so F = (4/3) E* sqrt(d/2) (s/2)^(3/2) = (1/3) E* sqrt(d) s^(3/2)
// (Johnson 1985, Contact Mechanics, ch. 4). Least squares on c in
// F = c s^(3/2) over the rows before the peak with 0 < F <= f_limit and s > 0:
//   c = sum F_i s_i^(3/2) / sum s_i^3,   E* = 3 c / sqrt(d)
// and, independently, the log-log slope: the least-squares line of ln F against ln s over the
// same rows (1.5 for a Hertzian start).
//
// Strengths: sigma_B = 4 F_B / (pi d^2) (nominal: the force over the granule's cross-section) and
// the Hiramatsu-Oka tensile strength sigma_t = 2.8 F_B / (pi d^2) (Hiramatsu & Oka 1966,
// Int. J. Rock Mech. Min. Sci. 3:89-99, for an irregular lump or sphere compressed between plates).
//
// Fragments: the connected components of the graph of N grains joined by the intact bonds
// (union-find with path halving and union by index, so the result does not depend on the bond
// order). A grain with no intact bond is a fragment of its own.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace granum::measure {

struct Breakage {
  bool found = false;
  std::size_t peak = 0;  // row of F_B
  std::size_t drop = 0;  // first row at or below (1 - breakage_drop) F_B
  double f_b = 0;        // [N]
  double s_b = 0;        // [m]
};
Breakage find_breakage(const std::vector<double>& s, const std::vector<double>& f, double breakage_drop,
                       double f_min = 0);

struct HertzFit {
  bool ok = false;
  std::size_t points = 0;
  double c = 0;        // F = c s^(3/2) [N/m^1.5]
  double e_eff = 0;    // E* = 3 c / sqrt(d) [Pa]
  double slope = 0;    // d ln F / d ln s [-] (0 with fewer than 2 distinct s)
  double s_max = 0;    // the largest s of the fitted rows [m]
  double rms_rel = 0;  // root mean square of (F_i - c s_i^1.5) / F_i over the rows [-]
};
// Rows [0, end) with f_from < F <= f_limit and s > 0; d the granule diameter [m]. f_from > 0 leaves
// out the seating of the first grains under the plates, where F grows by jumps.
HertzFit fit_hertz(const std::vector<double>& s, const std::vector<double>& f, double d, double f_limit,
                   std::size_t end, double f_from = 0);

inline double nominal_strength(double f_b, double d) { return 4.0 * f_b / (3.14159265358979323846 * d * d); }
inline double hiramatsu_oka_strength(double f_b, double d) { return 2.8 * f_b / (3.14159265358979323846 * d * d); }

// Component label of every grain 0..n-1: labels 0, 1, ... in the order of each component's lowest
// grain index. A bond with an index >= n is ignored.
std::vector<std::size_t> bond_components(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& bonds);

struct Fragments {
  std::size_t count = 0;        // components, single grains included
  std::size_t singles = 0;      // components of one grain
  std::vector<double> masses;   // per fragment [kg], largest first
  double total_mass = 0;        // [kg]
  double largest_fraction = 0;  // masses[0] / total_mass [-]
};
// Grains by id (any order; each id once) with their masses; bonds as (id_i, id_j) pairs. A bond
// naming an id that is not among the grains is ignored.
Fragments fragments(const std::vector<std::int64_t>& ids, const std::vector<double>& mass,
                    const std::vector<std::pair<std::int64_t, std::int64_t>>& bonds);

}  // namespace granum::measure
