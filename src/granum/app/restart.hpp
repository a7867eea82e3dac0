// Continuing a run from a checkpoint: what `granum restart` and Python's Simulation.restart share
// (docs/cli.md, "Continuing a run"; docs/python.md, "Restarting from Python").
//
// The case is the text and overrides stored in the checkpoint, with the request's --set values
// added after them; the inputs the run began with must be unchanged (restart_guard.hpp) unless
// accepted; the run folder is the one the checkpoint lies in unless another is given, and a later
// checkpoint there is never overwritten. With --set the run goes on from the first stage the
// change touched (continuation.hpp).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/io/checkpoint.hpp"

namespace granum::app {

class Runner;

struct RestartRequest {
  std::string checkpoint;         // a checkpoint file, or a run folder (its newest checkpoint)
  std::string out;                // empty: the checkpoint's own run folder
  std::vector<std::string> sets;  // KEY=VALUE, changing the case from here on
  int threads = 0;                // > 0: replaces [simulation] threads
  bool accept_changed = false;    // continue although an input file changed
  // how the caller spells the two ways out, in its messages
  std::string accept_hint = "--accept-changed";
  std::string out_hint = "--out NEW_DIR";
};

struct PreparedRestart {
  std::filesystem::path checkpoint;
  std::filesystem::path from;  // the run folder the checkpoint belongs to
  std::filesystem::path out;   // where the run goes on
  CaseConfig before;           // the case as the run had it (without the request's sets)
  CaseConfig config;           // the case from here on
  BuiltCase built;             // the engine, restored from the checkpoint
  RunnerState state;
  std::vector<io::InputFile> inputs;  // RunOptions::inputs, paths as the run began
  std::vector<std::string> changed;   // inputs that changed and were accepted (to warn about)
};

// The newest checkpoint of a run folder (its checkpoints/, final.ckpt of a completed run), or
// `path` itself when it is a file.
std::string find_checkpoint(const std::string& path);

// Reads, checks and restores; throws InputError naming the checkpoint for every refusal.
// Applies the thread count (the request's, else the case's) before the build.
PreparedRestart prepare_restart(const RestartRequest& q);

// After Runner r(p.config, std::move(p.built), ...): takes over the earlier outputs and the stage
// state, and with sets moves to the first stage they changed (InputError when the run has
// finished and they change nothing left to run).
void resume_restart(Runner& r, const PreparedRestart& p, const RestartRequest& q);

}  // namespace granum::app
