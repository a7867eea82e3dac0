// What a blow-up leaves behind, and why it happened (issue 8).
//
// The hint ranks four causes by the evidence of the blown-up state, instead of always naming dt:
//   stiffness   the grains are too soft for the load: the worst overlap is above max_overlap while
//               the grains move slowly (a quasi-static overlap, not an impact); score
//               (delta/R / max_overlap) (1 - v_max / v_c)
//   wall speed  a wall moves into the grains faster than a Hertz impact can take: score v_wall / v_c
//   insertion   the blow-up follows an insertion (stage start or pour batch) within 500 steps
//   time step   dt / dt_Rayleigh against the practice limit 0.3: score (dt/dt_R) / 0.3
// v_c is the impact speed at which a Hertz contact of the fastest grain with a rigid wall reaches
// the overlap limit: from the maximum overlap of a Hertz impact,
//   delta_max = (15 m v^2 / (16 E* sqrt(R)))^(2/5)   (K. L. Johnson, 1985, Contact Mechanics,
// Cambridge University Press, section 11.4), v_c = sqrt(16 E* sqrt(R) delta_c^(5/2) / (15 m)),
// delta_c = max_overlap R, E* = E / (1 - nu^2). Causes with a score above 0.5 are named, highest first;
// the time step is always listed last when no cause stands out.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "granum/app/case_config.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/io/checkpoint.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::app {

// The blow-up message of the engine with its generic last sentence replaced by the ranked causes.
std::string explain_blow_up(const std::string& engine_message, const CaseConfig& c, const sim::Simulation& sim,
                            const RunnerState& st);

class Runner;

// After a blow-up, blowup/ in the run's folder (its RunOptions::out) keeps the last good step and the blown-up one:
// last_good.ckpt (restartable: granum restart DIR/blowup/last_good.ckpt), blown_up.ckpt (for
// inspection; a restart refuses its non-finite values), and last_good/ and blown_up/ ParaView
// series (particles.pvd). The last good step is replayed, bitwise, from the run's last checkpoint
// (or `resumed_from`, or the start) to the step before the blow-up: nothing is copied per step in
// the run. Returns the line that says what was kept ("kept in DIR: ...").
std::string keep_blow_up(const Runner& r, const CaseConfig& c, const std::filesystem::path& resumed_from);

}  // namespace granum::app
