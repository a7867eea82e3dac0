// A lab test as a module (ARCHITECTURE.md, "Adding a lab test").
//
// A lab test owns a case-file section ([oedometer], later [crushing], [triaxial]): its keys (a
// KeyTable), the stages it generates, the end conditions of those stages, its measurement
// columns in series.csv, its files, its summary in run.json and on the terminal, and its plots
// (scripts/plots/<section>.py). The runner is a stage engine that calls these hooks in order and
// names no lab test; the case parser hands each registered section to its module
// (protocol/registry.cpp).
//
// The hooks run once per stage or per output row, never per contact: a virtual call is fine here.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "granum/app/key_table.hpp"
#include "granum/core/types.hpp"
#include "granum/core/vec3.hpp"

namespace granum::sim {
class Simulation;
}
namespace granum::app {
struct CaseConfig;
struct StageSpec;
struct BuiltCase;
struct RunnerState;
struct ServoSpec;
class JsonWriter;
class TableReader;
}  // namespace granum::app

namespace granum::protocol {

// What the runner lends a lab test while it runs. On several MPI ranks (docs/parallel.md) every
// rank runs the same hooks with the same calls: a hook reads the grains through view() and moves
// plates through move_wall() or set_servo(), so that every rank takes the same decisions.
struct LabContext {
  // The live run. Its walls (forces included), clock and whole-run statistics (kinetic_energy,
  // coordination_number, bond_counts, measure::wall_load) are the same on every rank; its grains
  // and contact rows, on several ranks, are one rank's share: read those through view().
  sim::Simulation& sim;
  // Every grain of the run with its rows and bonds, slots in id order on several ranks (the
  // replica, kept until the run changes), the live run itself on one. Sums over grains go in id
  // order (ParticleStore::by_id) so that both give the same bits. Collective on several ranks.
  std::function<const sim::Simulation&()> view;
  // Moves wall `wall` by `shift` [m] (its point and displacement), as placing a plate does, and
  // has the neighbour lists rebuilt.
  std::function<void(int wall, const Vec3& shift)> move_wall;
  const app::CaseConfig& c;
  const app::BuiltCase& b;
  const app::RunnerState& st;  // stage index, stage records, stage start time and step
  std::filesystem::path out;   // the run folder
  std::function<void(const std::string& kind, const std::string& message)> event;  // events.csv
  std::function<void(const std::string& message)> warn;                            // stderr + events.csv
  // Puts a sim wall under a pressure servo (as a stage's `servo = {...}` does) until the next stage.
  std::function<void(int wall, const app::ServoSpec& servo)> set_servo;
};

// A running lab test; its whole state is encode()d into every checkpoint.
class LabTest {
 public:
  virtual ~LabTest() = default;
  // Extra series.csv columns, each ",name [unit]"; the same number as series_columns() gives.
  virtual std::string series_header() const = 0;
  // After the runner's own stage-start actions (insertion, wall motions, gravity).
  virtual void begin_stage(LabContext&) {}
  virtual void end_stage(LabContext&, const std::string& /*reason*/) {}
  // One series row's columns (",v1,v2,..."); also where the test records its curves.
  virtual std::string series_columns(LabContext&) = 0;
  // End condition of a stage this test generated (StageSpec::owner): true when it is over.
  virtual bool stage_done(LabContext&, const app::StageSpec&) { return false; }
  virtual std::string stage_progress(LabContext&, const app::StageSpec&) { return {}; }
  // At the end of the run (also of an interrupted or failed one): its files in the run folder.
  virtual void finish(LabContext&) {}
  // Its object in run.json ("oedometer": {...}).
  virtual void summary_json(app::JsonWriter&, LabContext&) const = 0;
  // Lines printed at the end of `granum run`: the same numbers as summary_json.
  virtual std::string summary_text(LabContext&) const = 0;
  // Non-empty when the test did not achieve what it was asked (a target not reached): the run
  // then ends with status "incomplete" and exit code 5 (docs/cli.md).
  virtual std::string missed() const { return {}; }
  virtual std::vector<std::uint8_t> encode() const = 0;
  virtual void decode(const std::vector<std::uint8_t>&) = 0;
  // After decode() on a restart, inside the stage it was in: re-apply what it set (servos).
  virtual void resume(LabContext&) {}
  // A finished or stopped run continued with a changed case (`granum restart DIR --set ...`):
  // old_names are the old case's stage names; the test maps its records' stage references to
  // the new case (by name) and reopens what no longer holds (a target that was raised).
  virtual void remap_stages(LabContext&, const std::vector<std::string>& /*old_names*/) {}
};

// `granum check`'s step count of a stage a lab test generates, whose end only the running test
// knows: `expected` steps to the point `basis` states, `at_most` a bound; -1 where unknown.
struct StepEstimate {
  double expected = -1, at_most = -1;
  std::string basis;
};

// A parsed section: plain config, resolved against the case's walls and stages.
struct LabTestSpec {
  virtual ~LabTestSpec() = default;
  virtual std::string section() const = 0;
  // The loaded area of a wall the test defines ([m^2], 0 for none): servos and
  // wall_pressure_above stages on its plates need no area of their own.
  virtual real_t area_of(const std::string& /*wall*/) const { return 0; }
  // After every [[stage]] is read: check stage references, append the stages it generates.
  virtual void complete(app::CaseConfig&, const app::TableReader&) {}
  // The resolved section in run.json's "case".
  virtual void config_json(app::JsonWriter&) const = 0;
  // Its test stresses by key ("target_pressure", "load_steps[2]") [Pa], for the unit-slip check.
  virtual std::vector<std::pair<std::string, real_t>> test_pressures() const { return {}; }
  // FILE:LINE:COLUMN of its section.
  virtual std::string where() const = 0;
  // What `granum check` prints about it (generated stages, derived speeds), lines.
  virtual std::string check_text() const { return {}; }
  // The steps of stage `s` (one it generated) for `granum check`, from the built case (whose
  // grains may be still to come: a granule that check does not build).
  virtual StepEstimate estimate_steps(const app::CaseConfig&, const app::BuiltCase&, const app::StageSpec&) const {
    return {};
  }
  virtual std::unique_ptr<LabTest> start(const app::BuiltCase&) const = 0;
};

struct LabTestModule {
  std::string section;             // the case-file table: "oedometer"
  const app::KeyTable& (*keys)();  // its keys, declared once
  // Reads the section after every [[wall]] is read (before the stages).
  std::shared_ptr<LabTestSpec> (*parse)(const app::TableReader&, const app::CaseConfig&);
};

// Every lab test granum knows, one line each in protocol/registry.cpp.
const std::vector<LabTestModule>& lab_tests();

}  // namespace granum::protocol
