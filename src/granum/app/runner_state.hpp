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

// A pour (generate::Pour) in progress or done: its whole state.
struct PourRecord {
  std::uint32_t source = 0;       // index of its [[particles]] block
  std::vector<double> remaining;  // diameters still to insert [m]
  std::uint64_t counter = 0;      // RNG counter of the placement
  std::int64_t inserted = 0;
  std::int64_t drawn = 0;       // grains drawn up front
  double t0 = 0;                // [s], first batch
  std::int64_t next_batch = 1;  // index of the next batch (at t0 + k batch_every)
};

struct RunnerState {
  std::uint32_t stage = 0;     // index of the current stage
  bool stage_started = false;  // its start actions (insertion, wall motions, gravity) are done
  double stage_t0 = 0;         // [s]
  double held_since = -1;      // [s]: the stage's condition has held at every test since; -1: not held
  std::int64_t stage_step0 = 0;
  std::vector<Vec3> wall_disp0;  // wall displacements at the stage start [m]
  std::int64_t series_next = 0;  // index of the next time-cadence series row
  std::int64_t vtk_next = 0;     // index of the next time-cadence frame
  std::int64_t last_series_step = -1, last_vtk_step = -1;
  std::vector<double> vtk_times;                     // frames written so far [s]
  std::int64_t checkpoints = 0;                      // written so far
  double dt = 0, dt_rayleigh = 0;                    // [s]
  double wall_seconds = 0;                           // wall clock of the run before this segment [s]
  std::int64_t segments = 1;                         // 1 + restarts
  std::vector<StageRecord> stages;                   // started stages
  std::string out_dir;                               // where the run wrote its outputs
  std::vector<PourRecord> pours;                     // pours begun so far
  std::int64_t removed = 0;                          // grains removed by leveling (remove_above)
  double removed_volume = 0, removed_mass = 0;       // [m^3], [kg]
  std::vector<std::vector<std::uint8_t>> lab_state;  // per lab test (CaseConfig::lab_tests): its encode()
  std::vector<std::vector<std::int64_t>> track_ids;  // per [[track]]: the picked ids, empty until picked
  std::vector<std::uint8_t> track_picked;
  std::vector<double> servo_from, servo_t0;  // per sim wall: load at the servo's start [Pa], its start time [s]
};

std::vector<std::uint8_t> encode(const RunnerState& s);
// Throws granum::FileFormatError when the bytes are not a runner state of this version.
RunnerState decode_runner_state(const std::vector<std::uint8_t>& bytes);

}  // namespace granum::app
