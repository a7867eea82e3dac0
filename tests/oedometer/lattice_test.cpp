// Lattice limit of the oedometer (issue: "Lattice limit"). A simple-cubic stack of equal
// frictionless spheres in a square box of rigid planes, compressed by the top plate.
//
// Reference, derived here: every column carries the same force F through n_z spheres in series,
// with n_z - 1 sphere-sphere Hertz contacts (R* = R/2, E*_ss = E / (2 (1 - nu^2))) and two
// sphere-plate contacts (R* = R, E*_sw = E / (1 - nu^2), rigid plates). Each Hertz contact
// closes by delta(F) = (3 F / (4 E* sqrt(R*)))^(2/3), so the plate displacement is
//   u(F) = (n_z - 1) delta_ss(F) + 2 delta_sw(F)
// and the vertical stress is sigma = F / (2R)^2. u(F) is inverted by bisection. The sides carry
// no load (no Poisson effect in a frictionless lattice), so K0 = 0, and the initial void ratio
// is e0 = (2R)^3 / ((4/3) pi R^3) - 1 = 6/pi - 1 = 0.910.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "granum/measure/oedometer.hpp"
#include "granum/protocol/pressure_servo.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {

constexpr real_t R = 0.5e-3, E = 73e9, nu = 0.17, rho = 2650;
constexpr int nx = 3, ny = 3, nz = 5;

real_t delta_of(real_t f, real_t e_eff, real_t r_eff) {
  return std::pow(3 * f / (4 * e_eff * std::sqrt(r_eff)), 2.0 / 3.0);
}

real_t stack_displacement(real_t f) {
  return (nz - 1) * delta_of(f, E / (2 * (1 - nu * nu)), R / 2) + 2 * delta_of(f, E / (1 - nu * nu), R);
}

real_t stress_of_displacement(real_t u) {
  real_t lo = 0, hi = 100;
  for (int k = 0; k < 200; ++k) {
    const real_t mid = 0.5 * (lo + hi);
    (stack_displacement(mid) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / (4 * R * R);
}

struct Stack {
  sim::Simulation sim;
  measure::OedometerCell cell;
};

Stack make_stack(real_t e_n) {
  state::MaterialTable mt;
  mt.add(test::material(E, nu, rho, e_n, 0.0, 0.0));
  mt.add(test::rigid(e_n, 0.0, 0.0));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("hertz_mindlin");
  cfg.gravity = {};
  cfg.dt = 1e-7;
  cfg.local_damping = 0.7;  // quasi-static loading (PFC local damping)
  Stack st{sim::Simulation(mt, cfg), {}};
  const real_t Lx = nx * 2 * R, Ly = ny * 2 * R, H = nz * 2 * R;
  auto& s = st.sim;
  const int bottom = s.add_wall(test::plane({0, 0, 0}, {0, 0, 1}));
  const int top = s.add_wall(test::plane({0, 0, H}, {0, 0, -1}));
  s.add_wall(test::plane({0, 0, 0}, {1, 0, 0}));
  s.add_wall(test::plane({Lx, 0, 0}, {-1, 0, 0}));
  s.add_wall(test::plane({0, 0, 0}, {0, 1, 0}));
  s.add_wall(test::plane({0, Ly, 0}, {0, -1, 0}));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        s.add_particle({-1, R, 0, {(2 * i + 1) * R, (2 * j + 1) * R, (2 * k + 1) * R}, {}, {}});
  st.cell.top = top;
  st.cell.bottom = bottom;
  st.cell.area = Lx * Ly;
  return st;
}

TEST(OedometerLattice, InitialVoidRatioIsLoosestRegularPacking) {
  auto st = make_stack(0.5);
  st.sim.compute_forces();
  const auto o = measure::measure_oedometer(st.sim, st.cell);
  EXPECT_NEAR(o.void_ratio, 6 / pi - 1, 1e-12);
}

TEST(OedometerLattice, StressDisplacementFollowsHertzStack) {
  auto st = make_stack(0.5);
  auto& s = st.sim;
  const real_t v = 1e-3;  // plate speed [m/s]; the stack's wave transit is ~1 us, so this is slow
  auto& top = s.walls()[static_cast<std::size_t>(st.cell.top)];
  top.motion.kind = walls::MotionKind::constant;
  top.motion.velocity = {0, 0, -v};
  const real_t u_end = 3.5e-6;  // about 400 kPa
  int checked = 0;
  real_t worst = 0;
  while (top.displacement.z > -u_end) {
    s.step();
    const real_t u = -top.displacement.z;
    if (s.step_count() % 500 == 0 && u > 0.3 * u_end) {
      const auto o = measure::measure_oedometer(s, st.cell);
      const real_t ref = stress_of_displacement(u);
      EXPECT_NEAR(o.p_top / ref, 1.0, 0.01) << "u = " << u;
      EXPECT_NEAR(o.p_bottom / ref, 1.0, 0.01) << "u = " << u;
      EXPECT_NEAR(o.k0, 0.0, 1e-9);
      worst = std::max({worst, std::fabs(o.p_top / ref - 1), std::fabs(o.p_bottom / ref - 1)});
      ++checked;
    }
  }
  EXPECT_GT(checked, 5);
  std::printf("lattice stack: largest deviation from the Hertz stack %.3g over %d samples\n", worst, checked);
  // void ratio from the height agrees with Eq. (2) at constant grain volume
  const auto o = measure::measure_oedometer(s, st.cell);
  const real_t e0 = 6 / pi - 1, h0 = nz * 2 * R;
  EXPECT_NEAR(o.void_ratio, e0 - (u_end / h0) * (1 + e0), 1e-3 * (u_end / h0));
}

TEST(OedometerLattice, ServoHoldsTargetPressure) {
  auto st = make_stack(0.5);
  auto& s = st.sim;
  protocol::PressureServo servo({st.cell.top, st.cell.area, 0.5, 0.01});
  const real_t target = 200e3;
  for (int k = 0; k < 20000; ++k) {
    servo.update(s, target);
    s.step();
  }
  // hold: every sample of the last stretch within 2 % of the target
  for (int k = 0; k < 5000; ++k) {
    const real_t sigma = servo.update(s, target);
    s.step();
    if (k % 100 == 0) {
      EXPECT_NEAR(sigma / target, 1.0, 0.02) << k;
    }
  }
  const auto o = measure::measure_oedometer(s, st.cell);
  EXPECT_NEAR(o.p_bottom / target, 1.0, 0.02);
  // and the plate sits where the Hertz stack puts 200 kPa
  const real_t u = -s.walls()[static_cast<std::size_t>(st.cell.top)].displacement.z;
  EXPECT_NEAR(stress_of_displacement(u) / target, 1.0, 0.02);
}

// accel_time: the plate's speed grows by v_max dt / accel_time per step from rest (it approaches a
// sample it does not touch at v_max, so the ramp alone sets its speed).
TEST(OedometerLattice, ServoSpeedRampsOverAccelTime) {
  auto st = make_stack(0.5);
  auto& s = st.sim;
  auto& top = s.walls()[static_cast<std::size_t>(st.cell.top)];
  top.point.z += 50e-6;  // 50 um above the stack: nothing touches for the whole ramp
  s.invalidate_neighbors();
  const real_t v_max = 0.01, t_ramp = 200 * s.dt();
  protocol::PressureServoConfig c{st.cell.top, st.cell.area, 0.5, v_max};
  c.accel_time = t_ramp;
  protocol::PressureServo servo(c);
  for (int k = 1; k <= 300; ++k) {
    servo.update(s, 100e3);
    const real_t v = -top.motion.velocity.z;  // into the sample
    const real_t want = std::min(v_max, k * v_max * s.dt() / t_ramp);
    ASSERT_NEAR(v / want, 1.0, 1e-9) << "step " << k;
    s.step();
  }
}

}  // namespace
