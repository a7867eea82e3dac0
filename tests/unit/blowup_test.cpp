// Blow-up detection: each way a run can become unphysical stops it with a diagnosis that names the
// grains, the overlap and the time step against the Rayleigh step.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "granum/core/error.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {

sim::Simulation pair(real_t dt, real_t v) {
  state::MaterialTable mt;
  mt.add(test::material(7e10, 0.3, 2700, 0.5));
  mt.add(test::rigid());
  sim::SimulationConfig cfg;
  cfg.gravity = {};
  cfg.dt = dt;
  sim::Simulation s(mt, cfg);
  s.add_particle({7, 1e-3, 0, {0, 0, 1.0005e-3}, {0, 0, -v}, {}});
  s.add_particle({9, 1e-3, 0, {0, 0, -1.0005e-3}, {0, 0, v}, {}});
  return s;
}

std::string run_until_error(sim::Simulation& s, int steps) {
  try {
    s.run(steps);
  } catch (const BlowUpError& e) {
    return e.what();
  }
  return {};
}

TEST(BlowUp, HugeTimeStepGivesOverlapDiagnosis) {
  // dt = 50 Rayleigh steps: the grains pass deep into each other within one step.
  auto s = pair(1e-7, 5.0);
  const real_t dt_r = s.rayleigh_step();
  s.set_dt(50 * dt_r);
  const std::string msg = run_until_error(s, 1000);
  ASSERT_FALSE(msg.empty()) << "no blow-up detected";
  EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("grains 7 and 9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Rayleigh"), std::string::npos) << msg;
}

TEST(BlowUp, NonFiniteStateIsCaught) {
  auto s = pair(1e-8, 0.0);
  s.step();
  s.particles().v[0].x = std::numeric_limits<real_t>::quiet_NaN();
  const std::string msg = run_until_error(s, 5);
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

TEST(BlowUp, RunawaySpeedIsCaught) {
  auto s = pair(1e-8, 0.0);
  s.step();
  s.particles().v[1] = {0, 2e5, 0};  // moves 2 mm per step, twice its radius
  const std::string msg = run_until_error(s, 5);
  EXPECT_NE(msg.find("too far"), std::string::npos) << msg;
  EXPECT_NE(msg.find("id "), std::string::npos) << msg;
}

TEST(BlowUp, ModerateStepRunsClean) {
  // the same impact at 0.2 dt_R is resolved without any alarm (the checks do not fire falsely)
  auto s = pair(1e-7, 5.0);
  s.set_dt(0.2 * s.rayleigh_step());
  EXPECT_EQ(run_until_error(s, 20000), "");
}

}  // namespace
