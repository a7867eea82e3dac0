// PressureServo: drives a `controlled` wall along its normal so that the grains' normal stress on
// it follows a target (the PFC-style servo of Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci.; docs/references.md).
//
//   sigma   = N_w / A                           measured stress [Pa] (measure/wall_load.hpp)
//   v_n     = G (sigma_target - sigma),  |v_n| <= v_max      wall speed into the sample [m/s]
//   G       = alpha A / (K_w dt + C_w)          gain [m/(Pa s)]
// K_w and C_w are the summed normal stiffness (dF/d delta) and dashpot coefficient of the grains
// touching the wall. A wall step v dt changes the stress by K_w v dt / A through the springs and
// C_w dv / A at once through the dashpots; with this gain and alpha < 1 neither path overshoots
// (with K_w dt alone, measured: the dashpot path made the wall chatter between +-v_max).
// While nothing touches, the wall approaches at v_max.
// With accel_time > 0 the speed grows by at most v_max dt / accel_time per step (it may fall at
// once): a new target then does not hit the sample with a velocity jump, whose stress wave makes
// the plate's and the floor's pressures differ until it has crossed the sample.
#pragma once
#include "granum/sim/simulation.hpp"

namespace granum::protocol {

struct PressureServoConfig {
  int wall = -1;
  real_t area = 0;      // A [m^2]
  real_t alpha = 0.5;   // [-], in (0, 1)
  real_t v_max = 0.01;  // [m/s]
  real_t accel_time = 0;  // [s]; 0: no limit on the growth of the speed
};

class PressureServo {
 public:
  explicit PressureServo(PressureServoConfig c) : c_(c) {}
  // Sets the wall's velocity for the next step; returns the measured stress [Pa].
  real_t update(sim::Simulation& s, real_t sigma_target);
  const PressureServoConfig& config() const { return c_; }

 private:
  PressureServoConfig c_;
};

struct WallStiffness {
  real_t k = 0;  // summed normal stiffness dF_n/d delta [N/m]
  real_t c = 0;  // summed normal dashpot coefficient [N s/m]
};
// Of the touching grains on a wall.
WallStiffness wall_contact_stiffness(const sim::Simulation& s, int wall);

}  // namespace granum::protocol
