// Runner: runs the stages of a case in order and writes its outputs (docs/cli.md, "Outputs").
//
// Per step, in this order: servo walls set their velocity from the last force, the engine steps,
// outputs that are due are written (series row, ParaView frame), the stage's end condition is
// checked (cheap ones every step, the kinetic energy every check_every steps), a stage that ended
// is closed and the next one begun (its grains inserted, its wall motions and gravity applied),
// and last a checkpoint is written when due or when the stop test says so. Every decision that
// changes the simulation depends on simulated time and step counts only, never on the wall
// clock, so a run restarted from a checkpoint continues bitwise.
//
// Outputs in the run folder: run.json, series.csv, events.csv, vtk/ (ParaView), checkpoints/,
// particles_final.csv. Every file is written atomically (io::write_atomically).
#pragma once
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/csv_log.hpp"
#include "granum/app/progress.hpp"
#include "granum/app/run_report.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/io/checkpoint.hpp"
#include "granum/io/vtk_writer.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

struct RunOptions {
  std::filesystem::path out;
  bool quiet = false;
  std::string command_line;
  std::vector<io::InputFile> inputs;         // the case's input files at the start (restart_guard.hpp)
  std::optional<std::int64_t> stop_at_step;  // stop there with checkpoints/stop.ckpt (a blow-up replay)
  // The stop test, asked every `stop_every` steps: a nonzero answer (the signal number, SIGINT or
  // SIGTERM) ends the run with a checkpoint (RunOutcome::interrupted). Empty: the flag that
  // catch_stop_signals() sets (the program's). The engine installs no signal handler itself.
  std::function<int()> stop;
  std::int64_t stop_every = 1;
  // Where the progress goes, at most every 0.2 s: empty, the terminal (progress.hpp).
  std::function<void(const ProgressInfo&)> progress;
  // Where warnings and notes go (one line each, without "granum: "): empty, stderr.
  std::function<void(const std::string&)> message;
  // Extra series.csv columns after the engine's and the lab tests' ("name [unit]"), and a row's
  // values as ",v1,v2" (Python's: granum.Simulation(series=...)). A continuation of the run must
  // give the same columns: resume() refuses one that would drop them.
  std::vector<std::string> extra_series;
  std::function<std::string()> extra_series_row;
  // Told of each output as it is written: a series.csv row ("series", the file), a ParaView frame
  // ("vtk", the folder) and a checkpoint ("checkpoint", its path), between two steps (Python:
  // Simulation.on_output, on_checkpoint).
  std::function<void(const std::string& kind, const std::string& path)> on_output;
  // The ranks of a decomposed run (docs/parallel.md): every rank runs this Runner with the same
  // case; the Simulation is shared out among them (Simulation::set_comm). Null or one rank: serial.
  parallel::Comm* comm = nullptr;
};

// incomplete: every stage ran, but a lab test did not achieve what it was asked (LabTest::missed);
// paused: run(pause) returned because pause() said so; run() again continues the same run
enum class RunOutcome { completed, interrupted, incomplete, paused };

class Runner {
 public:
  Runner(const CaseConfig& c, BuiltCase b, RunOptions o);

  // For a restart: the Simulation was restored from `checkpoint`, `s` is its runner state, and
  // the run's earlier outputs are in `from_dir` (series.csv and events.csv are taken up to the
  // checkpoint's step).
  void resume(RunnerState s, const std::filesystem::path& from_dir, const std::filesystem::path& checkpoint);
  // (tracked grains' files of the earlier segment are adopted up to the checkpoint's step too)

  // After resume(), for a run continued with a changed case (`granum restart DIR --set ...`):
  // go on from stage k of this case (the first that differs from the old one; old_names are the
  // old case's stage names), abandoning the stage in progress if k is not after it.
  void continue_at(std::size_t k, const std::vector<std::string>& old_names);

  // Throws BlowUpError from the engine (after writing run.json and the logs).
  RunOutcome run() { return run({}); }
  // The same, returning `paused` when `pause()` is true after a step (asked once the step is
  // complete: its outputs, stage change and checkpoint); a later call continues. Pausing changes
  // nothing in the run: its outputs equal an uninterrupted run's (granum.Simulation.step).
  RunOutcome run(const std::function<bool()>& pause);
  // Ends a paused run as the stop test does (events.csv, a checkpoint, run.json "interrupted"):
  // a stop that came between two run(pause) calls (Python: Ctrl-C in a callback).
  RunOutcome interrupt(int signal);
  bool under_way() const { return started_ && st_.stage < c_.stages.size(); }

  const sim::Simulation& sim() const { return *b_.sim; }
  // The engine, for changes between two steps of a paused run (the Python API's setters); the
  // caller invalidates the neighbour list when it moves grains.
  sim::Simulation& sim_for_update() { return *b_.sim; }
  // A checkpoint now, between two steps of a paused run: checkpoints/step_N.ckpt, kept and
  // pruned like the periodic ones; `granum restart` of it continues as from a periodic one.
  std::filesystem::path checkpoint_now() {
    periodic_checkpoint();
    return last_checkpoint_;
  }
  const RunnerState& state() const { return st_; }
  const RunOptions& options() const { return o_; }
  // The lab tests' summaries (the lines `granum run` ends with) and what they missed.
  std::string summary();
  std::string missed() const;
  const protocol::LabTest& lab(std::size_t k) const { return *labs_.at(k); }
  const std::filesystem::path& last_checkpoint() const { return last_checkpoint_; }
  // Wall-clock time of the run so far and of this process, with this process's step count.
  RunTimings timings() const;

 private:
  void begin_stage();
  // The end reason ("condition", "max_time") when the current stage is over, else ""; keeps
  // RunnerState::held_since of a hold_time.
  std::string check_end(const StageSpec& s);
  void end_stage(const std::string& reason);
  void apply_servos();
  // Puts sim wall w under the motion m from now on (a stage's [stage.walls.NAME] or a lab test's servo).
  void set_motion(int w, const MotionSpec& m);
  protocol::LabContext lab_context();
  std::string series_header_all() const;
  void finish_labs();
  // pours (generate::Pour): start those of the stage, run the batches that are due
  void start_pours(const std::string& stage);
  void run_pours();
  void pour_batch(PourRecord& p);
  void level(const StageSpec& s);
  void pick_tracks(const std::string& stage);
  void track_rows();
  bool all_poured() const;
  void write_outputs(bool force);
  void series_row();
  void vtk_frame();
  void checkpoint(const std::filesystem::path& path);
  void periodic_checkpoint();
  void event(const std::string& kind, const std::string& message);
  void warn(const std::string& message);
  void check_bonded_step(sim::Simulation& sim);
  void record_granule_events();
  void write_run_json(const std::string& status, const std::string& message = {});
  void write_final_particles();
  void report_progress();
  double wall_now() const;
  double stage_quantity(const StageSpec& s) const;
  std::string stage_quantity_text(const StageSpec& s) const;

  const CaseConfig& c_;
  BuiltCase b_;
  RunOptions o_;
  RunnerState st_;
  CsvLog series_, events_;
  std::unique_ptr<io::VtkSeries> vtk_;
  // A decomposed run's outputs and measurements read the replica of all ranks' grains
  // (Simulation::replica), made anew when the step or the grains changed since the last one.
  bool decomposed() const { return b_.sim->decomposed(); }
  void share_out();  // with RunOptions::comm of several ranks: the refusals, Simulation::set_comm
  const sim::Simulation& view();
  std::unique_ptr<sim::Simulation> view_;
  std::int64_t view_revision_ = -1;
  // The whole ranks agree on a decision that one rank takes by its clock or a signal.
  bool agreed(bool mine);
  int agreed(int mine);
  // The blow-up message of the first rank that found a bad grain (every rank's says which grains
  // of its own went wrong, or that another rank's did).
  std::string agreed_blow_up(const std::string& mine);
  Progress progress_;
  std::vector<std::optional<ServoSpec>> servo_;           // per sim wall, from the [[wall]] and started stages
  std::vector<CsvLog> tracks_;                            // per [[track]], open once picked
  std::vector<std::unique_ptr<protocol::LabTest>> labs_;  // per CaseConfig::lab_tests
  std::chrono::steady_clock::time_point t0_;
  double last_flush_ = 0, last_ckpt_wall_ = 0, stage_wall0_ = 0;
  std::int64_t stage_wall_step0_ = 0, segment_step0_ = 0;
  std::filesystem::path last_checkpoint_;
  std::vector<std::filesystem::path> checkpoints_;  // periodic ones kept, oldest first
  bool resumed_ = false;
  bool started_ = false;  // run() has opened the outputs; a call after a pause goes on
};

// The header of a [[track]]'s NAME.csv: time, step, then |v| and its difference per grain.
std::string track_header(const std::vector<std::int64_t>& ids);

// From here on SIGINT and SIGTERM are recorded, not fatal: `granum run` and `restart` call it
// before reading the case, so a signal during loading and building stops the run after its first
// step with a checkpoint (exit 4), like one during the run. The runner's default stop test reads
// this flag; a Runner given RunOptions::stop (Python) does not.
void catch_stop_signals();

// Exit status of the signal that stopped a run (SIGINT, SIGTERM), 0 when none.
int pending_signal();

}  // namespace granum::app
