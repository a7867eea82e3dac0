// The crushing test's analysis (measure/crush_analysis.hpp) on constructed input with known
// answers, and the contact energy closed forms (contact/energy.hpp) against a numerical integral
// of the force.
#include <gtest/gtest.h>

#include <cmath>

#include "granum/contact/energy.hpp"
#include "granum/contact/normal/hertz.hpp"
#include "granum/measure/crush_analysis.hpp"

using namespace granum;
using namespace granum::measure;

namespace {

// F = c s^1.5 up to s_peak, then a linear fall to `fall` x the peak over `n_fall` rows.
void hertz_then_drop(double c, double s_peak, int n, double fall, int n_fall, std::vector<double>& s,
                     std::vector<double>& f) {
  for (int k = 0; k <= n; ++k) {
    const double x = s_peak * k / n;
    s.push_back(x);
    f.push_back(c * x * std::sqrt(x));
  }
  const double fp = f.back();
  for (int k = 1; k <= n_fall; ++k) {
    s.push_back(s_peak * (1 + 0.01 * k));
    f.push_back(fp * (1 - (1 - fall) * k / n_fall));
  }
}

}  // namespace

TEST(CrushAnalysis, BreakageIsTheFirstPeakFollowedByTheDrop) {
  std::vector<double> s, f;
  hertz_then_drop(2e7, 1e-4, 200, 0.3, 10, s, f);  // F_B = 2e7 * (1e-4)^1.5 = 20 N at s = 0.1 mm
  const Breakage b = find_breakage(s, f, 0.2);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.peak, 200u);
  EXPECT_NEAR(b.f_b, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.s_b, 1e-4);
  // the fall reaches 0.8 F_B at row 200 + k with 0.7 k / 10 >= 0.2: k = 3 (2.857 rounds up)
  EXPECT_EQ(b.drop, 203u);
}

TEST(CrushAnalysis, SmallDropsBeforeTheBreakageAreNotIt) {
  // a 10 % dip at s = 1, recovery to a higher peak at s = 3, then a 50 % fall
  const std::vector<double> s{0, 1, 1.1, 2, 3, 3.1, 3.2};
  const std::vector<double> f{0, 10, 9, 12, 15, 10, 7.5};
  const Breakage b = find_breakage(s, f, 0.2);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.peak, 4u);
  EXPECT_EQ(b.drop, 5u);  // 10 <= 0.8 * 15
  EXPECT_DOUBLE_EQ(b.f_b, 15);
  EXPECT_DOUBLE_EQ(b.s_b, 3);
  // with a 5 % criterion the dip is the breakage
  const Breakage early = find_breakage(s, f, 0.05);
  EXPECT_EQ(early.peak, 1u);
  EXPECT_DOUBLE_EQ(early.f_b, 10);
}

TEST(CrushAnalysis, SeatingDipsBelowTheMinimumForceAreIgnored) {
  // the first contacts seat: 1 N, down to 0.4 N, then the real curve up to 50 N and a fall
  const std::vector<double> s{0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> f{0, 1, 0.4, 20, 50, 30, 10};
  EXPECT_EQ(find_breakage(s, f, 0.2).peak, 1u);  // without a minimum the dip is the breakage
  const Breakage b = find_breakage(s, f, 0.2, 0.1 * 50);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.peak, 4u);
  EXPECT_DOUBLE_EQ(b.f_b, 50);
  EXPECT_EQ(b.drop, 5u);
}

TEST(CrushAnalysis, NoDropNoBreakage) {
  std::vector<double> s, f;
  hertz_then_drop(1e6, 1e-3, 50, 1.0, 0, s, f);
  EXPECT_FALSE(find_breakage(s, f, 0.2).found);
  EXPECT_FALSE(find_breakage({}, {}, 0.2).found);
}

TEST(CrushAnalysis, HertzFitReturnsTheModulusAndTheSlope) {
  // F = (1/3) E* sqrt(d) s^1.5, E* = 3 GPa, d = 2 mm, up to 30 N, then a drop
  const double e = 3e9, d = 2e-3, c = e * std::sqrt(d) / 3;
  std::vector<double> s, f;
  const double s_peak = std::pow(30 / c, 2.0 / 3.0);
  hertz_then_drop(c, s_peak, 300, 0.2, 20, s, f);
  const Breakage b = find_breakage(s, f, 0.2);
  ASSERT_TRUE(b.found);
  const HertzFit h = fit_hertz(s, f, d, 0.3 * b.f_b, b.peak);
  ASSERT_TRUE(h.ok);
  EXPECT_NEAR(h.e_eff / e, 1.0, 1e-12);
  EXPECT_NEAR(h.slope, 1.5, 1e-9);
  EXPECT_LT(h.rms_rel, 1e-12);
  // rows up to 0.3 F_B: s <= 0.3^(2/3) s_peak
  EXPECT_LE(h.s_max, std::pow(0.3, 2.0 / 3.0) * s_peak * (1 + 1e-12));
  EXPECT_GT(h.points, 100u);
}

TEST(CrushAnalysis, HertzFitFromAForceLeavesOutTheSeating) {
  // a seating start, F = 0.05 F_B (s / s_seat)^0.5 (the first grains under the plates take load
  // at once), then Hertz, F = c s^1.5, continuous at s_seat: from 0.05 F_B the fit returns E* and
  // the slope 1.5 exactly; over all rows the seating pulls the slope well below 1.5
  const double e = 3e9, d = 2e-3, c = e * std::sqrt(d) / 3, f_b = 30;
  const double s_hz = std::pow(f_b / c, 2.0 / 3.0), s_seat = std::pow(0.05 * f_b / c, 2.0 / 3.0);
  std::vector<double> s, f;
  for (int k = 1; k <= 300; ++k) {
    const double x = s_hz * k / 300.0;
    s.push_back(x);
    f.push_back(x < s_seat ? 0.05 * f_b * std::sqrt(x / s_seat) : c * x * std::sqrt(x));
  }
  const HertzFit all = fit_hertz(s, f, d, 0.3 * f_b, s.size(), 0);
  const HertzFit from = fit_hertz(s, f, d, 0.3 * f_b, s.size(), 0.05 * f_b);
  ASSERT_TRUE(all.ok && from.ok);
  EXPECT_NEAR(from.slope, 1.5, 1e-9);
  EXPECT_NEAR(from.e_eff / e, 1.0, 1e-12);
  EXPECT_LT(all.slope, 1.3);
  EXPECT_LT(from.points, all.points);
}

TEST(CrushAnalysis, HertzFitOfALinearCurveHasSlopeOne) {
  std::vector<double> s, f;
  for (int k = 0; k <= 100; ++k) {
    s.push_back(1e-6 * k);
    f.push_back(1e5 * 1e-6 * k);  // F = k s
  }
  const HertzFit h = fit_hertz(s, f, 1e-3, 1e9, s.size());
  ASSERT_TRUE(h.ok);
  EXPECT_NEAR(h.slope, 1.0, 1e-9);
  EXPECT_GT(h.rms_rel, 0.05);  // a s^1.5 law does not fit a line
}

TEST(CrushAnalysis, Strengths) {
  const double f = 30, d = 2e-3;
  EXPECT_NEAR(nominal_strength(f, d), 4 * 30 / (M_PI * 4e-6), 1e-6);
  EXPECT_NEAR(hiramatsu_oka_strength(f, d) / nominal_strength(f, d), 0.7, 1e-12);
}

TEST(CrushFragments, EmptyBondListLeavesSingleGrains) {
  const Fragments fr = fragments({3, 1, 2}, {1.0, 2.0, 4.0}, {});
  EXPECT_EQ(fr.count, 3u);
  EXPECT_EQ(fr.singles, 3u);
  ASSERT_EQ(fr.masses.size(), 3u);
  EXPECT_DOUBLE_EQ(fr.masses[0], 4.0);
  EXPECT_DOUBLE_EQ(fr.masses[2], 1.0);
  EXPECT_DOUBLE_EQ(fr.largest_fraction, 4.0 / 7.0);
}

TEST(CrushFragments, ChainIsOneFragment) {
  std::vector<std::int64_t> ids;
  std::vector<double> m;
  std::vector<std::pair<std::int64_t, std::int64_t>> bonds;
  for (int k = 0; k < 50; ++k) {
    ids.push_back(100 + k);
    m.push_back(0.5);
    if (k > 0) bonds.emplace_back(100 + k, 99 + k);  // (higher, lower): the order within a pair does not matter
  }
  const Fragments fr = fragments(ids, m, bonds);
  EXPECT_EQ(fr.count, 1u);
  EXPECT_EQ(fr.singles, 0u);
  EXPECT_DOUBLE_EQ(fr.masses[0], 25.0);
  EXPECT_DOUBLE_EQ(fr.largest_fraction, 1.0);
  // one bond broken in the middle: two chains of 20 and 30 grains
  bonds.erase(bonds.begin() + 19);  // the bond (120, 119)
  const Fragments two = fragments(ids, m, bonds);
  EXPECT_EQ(two.count, 2u);
  EXPECT_DOUBLE_EQ(two.masses[0], 15.0);
  EXPECT_DOUBLE_EQ(two.masses[1], 10.0);
  EXPECT_DOUBLE_EQ(two.largest_fraction, 0.6);
}

TEST(CrushFragments, TwoClustersAndIsolatedGrainsInAnyOrder) {
  // cluster A: a ring 0-1-2-3-0 (mass 1 each); cluster B: a star 10-{11,12,13,14} (mass 2 each);
  // isolated 20 and 21 (mass 3); a bond to an unknown id (99) is ignored; a duplicate bond too
  const std::vector<std::int64_t> ids{21, 14, 3, 10, 0, 12, 1, 20, 13, 2, 11};
  std::vector<double> m;
  for (auto id : ids) m.push_back(id < 10 ? 1.0 : id < 20 ? 2.0 : 3.0);
  std::vector<std::pair<std::int64_t, std::int64_t>> bonds{{0, 1},   {1, 2},   {2, 3},   {3, 0}, {10, 11},
                                                           {12, 10}, {10, 13}, {14, 10}, {2, 1}, {20, 99}};
  const Fragments fr = fragments(ids, m, bonds);
  EXPECT_EQ(fr.count, 4u);
  EXPECT_EQ(fr.singles, 2u);
  ASSERT_EQ(fr.masses.size(), 4u);
  EXPECT_DOUBLE_EQ(fr.masses[0], 10.0);  // the star
  EXPECT_DOUBLE_EQ(fr.masses[1], 4.0);   // the ring
  EXPECT_DOUBLE_EQ(fr.masses[2], 3.0);
  EXPECT_DOUBLE_EQ(fr.masses[3], 3.0);
  EXPECT_DOUBLE_EQ(fr.total_mass, 20.0);
  EXPECT_DOUBLE_EQ(fr.largest_fraction, 0.5);
  // the same bonds in reverse order give the same labels
  std::vector<std::pair<std::size_t, std::size_t>> e{{0, 1}, {2, 3}, {5, 4}, {4, 0}};
  const auto a = bond_components(7, e);
  std::reverse(e.begin(), e.end());
  EXPECT_EQ(bond_components(7, e), a);
  EXPECT_EQ(a, (std::vector<std::size_t>{0, 0, 1, 1, 0, 0, 2}));
}

TEST(ContactEnergy, ClosedFormsEqualTheIntegralOfTheForce) {
  // Hertz: integrate F(delta) = (4/3) E* sqrt(R*) delta^1.5 with Simpson's rule
  state::PairParams p;
  p.E_eff = 7e10;
  contact::ContactGeometry g;
  g.r_eff = 5e-4;
  const double delta = 2e-6;
  const int n = 2000;
  double integral = 0;
  for (int k = 0; k <= n; ++k) {
    g.delta = delta * k / n;
    const double fk = contact::Hertz::evaluate(g, p).f_el;
    integral += fk * (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2));
  }
  integral *= delta / n / 3;
  EXPECT_NEAR(contact::hertz_normal_energy(p.E_eff, g.r_eff, delta) / integral, 1.0, 1e-6);
  // linear: integral of k x
  EXPECT_NEAR(contact::linear_normal_energy(1e5, 1e-4), 0.5 * 1e5 * 1e-8, 1e-20);
  // a tangential spring of stiffness k stretched by xi stores k xi^2 / 2 = T^2 / (2 k)
  const Vec3 xi{3e-6, -4e-6, 0};
  const double k = 2e5;
  EXPECT_NEAR(contact::spring_energy_from_displacement(k, xi), 0.5 * k * 25e-12, 1e-20);
  EXPECT_NEAR(contact::spring_energy_from_force(k, k * xi), contact::spring_energy_from_displacement(k, xi), 1e-20);
}
