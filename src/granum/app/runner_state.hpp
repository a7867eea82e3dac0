// RunnerState: what the runner needs, besides the Simulation, to continue a run bitwise after a
// restart. Stored as CheckpointMeta::runner_state (little-endian binary, versioned).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "granum/core/vec3.hpp"

namespace granum::app {

struct StageRecord {
  std::string name;
  double t_start = 0, t_end = -1;
  std::int64_t step_start = 0, step_end = -1;
  std::string end_reason;  // "condition", "max_time"; empty while running
};

struct RunnerState {
  std::uint32_t stage = 0;         // index of the current stage
  bool stage_started = false;      // its start actions (insertion, wall motions, gravity) are done
  double stage_t0 = 0;             // [s]
  std::int64_t stage_step0 = 0;
  std::vector<Vec3> wall_disp0;    // wall displacements at the stage start [m]
  std::int64_t series_next = 0;    // index of the next time-cadence series row
  std::int64_t vtk_next = 0;       // index of the next time-cadence frame
  std::int64_t last_series_step = -1, last_vtk_step = -1;
  std::vector<double> vtk_times;   // frames written so far [s]
  std::int64_t checkpoints = 0;    // written so far
  double dt = 0, dt_rayleigh = 0;  // [s]
  double wall_seconds = 0;         // wall clock of the run before this segment [s]
  std::int64_t segments = 1;       // 1 + restarts
  std::vector<StageRecord> stages; // started stages
  std::string out_dir;             // where the run wrote its outputs
};

std::vector<std::uint8_t> encode(const RunnerState& s);
// Throws granum::FileFormatError when the bytes are not a runner state of this version.
RunnerState decode_runner_state(const std::vector<std::uint8_t>& bytes);

}  // namespace granum::app
