// The runner: stage end conditions trigger when they should (a time stage within one dt of its
// duration, a wall moving at constant speed at the analytic time), stages compose, and the
// outputs exist with the documented columns.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/runner.hpp"
#include "program_test_util.hpp"

namespace granum::app {
namespace {

std::string tiny() { return test::tiny_case(); }

std::filesystem::path out_dir(const std::string& name) {
  const auto p = std::filesystem::path(testing::TempDir()) / ("granum_runner_test_" + name);
  std::filesystem::remove_all(p);
  return p;
}

// The runner keeps a reference to its case, so both live on the heap.
struct RunResult {
  std::unique_ptr<CaseConfig> c;
  std::unique_ptr<Runner> r;
};

RunResult run_case(const std::string& text, const std::string& name, const std::vector<std::string>& sets = {}) {
  RunResult run{std::make_unique<CaseConfig>(parse_case(text, name + ".toml", sets)), nullptr};
  RunOptions o;
  o.out = out_dir(name);
  o.quiet = true;
  run.r = std::make_unique<Runner>(*run.c, build_case(*run.c), o);
  EXPECT_EQ(run.r->run(), RunOutcome::completed);
  return run;
}

TEST(Runner, TimeStageEndsWithinOneStep) {
  // 0.0010003 s is not a whole number of steps of 2e-6 s
  const RunResult run = run_case(tiny(), "time", {"stage[1].time=0.0010003"});
  const auto& st = run.r->state().stages;
  ASSERT_EQ(st.size(), 1u);
  const double dt = run.r->sim().dt();
  EXPECT_LE(std::fabs(st[0].t_end - 0.0010003), dt) << st[0].t_end;
  EXPECT_EQ(st[0].end_reason, "condition");
  EXPECT_EQ(st[0].step_end, static_cast<std::int64_t>(std::llround(0.0010003 / dt)));
}

TEST(Runner, StepsStageIsExact) {
  std::string t = tiny();
  t.replace(t.find("time = 0.002"), 12, "steps = 137");
  const RunResult run = run_case(t, "steps");
  EXPECT_EQ(run.r->state().stages[0].step_end, 137);
}

TEST(Runner, WallDisplacementEndsAtAnalyticTime) {
  std::string t = tiny();
  t += R"(
[[stage]]
name = "lower"
wall_displacement = { wall = "floor", value = 0.0003 }
max_time = 1.0
[stage.walls.floor]
velocity = [0, 0, -0.1]
)";
  const RunResult run = run_case(t, "wall");
  const auto& st = run.r->state().stages;
  ASSERT_EQ(st.size(), 2u);
  const double dt = run.r->sim().dt();
  const double analytic = 0.0003 / 0.1;  // 3 ms after the stage start
  EXPECT_EQ(st[1].end_reason, "condition");
  EXPECT_LE(std::fabs((st[1].t_end - st[1].t_start) - analytic), dt) << st[1].t_end - st[1].t_start;
  EXPECT_NEAR(run.r->sim().walls()[0].displacement.z, -0.0003, 1e-12);
  // the second stage starts where the first ended
  EXPECT_EQ(st[1].step_start, st[0].step_end);
}

TEST(Runner, KineticEnergyStageEndsBelowThreshold) {
  std::string t = tiny();
  t += R"(
[[stage]]
name = "rest"
kinetic_energy_below = 1e-9
check_every = 10
max_time = 0.5
)";
  const RunResult run = run_case(t, "ke");
  const auto& st = run.r->state().stages;
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[1].end_reason, "condition");
  EXPECT_LT(run.r->sim().kinetic_energy() + run.r->sim().rotational_energy(), 1e-9);
  EXPECT_EQ((st[1].step_end - st[1].step_start) % 10, 0);
}

// hold_time against the flight of one grain thrown up at v0 (no contact, gravity g): its kinetic
// energy m (v0 - g t)^2 / 2 is below X = m (g t_w)^2 / 2 from t_a - t_w to t_a + t_w around the
// apex t_a = v0 / g. Without a hold the stage ends at t_a - t_w; with hold_time H < 2 t_w at
// t_a - t_w + H; with H > 2 t_w the condition fails before it has held long enough and never holds
// again (the grain falls on), so the stage runs to max_time.
// tiny.toml with one grain, the floor far below it, and one stage that ends at the apex.
std::string thrown_grain() {
  std::string t = tiny();
  const std::string settle = "[[stage]]\nname = \"settle\"\ntime = 0.002\n";
  t.replace(t.find(settle), settle.size(),
            "[[stage]]\nname = \"apex\"\nkinetic_energy_below = 2.0e-9\ncheck_every = 1\nmax_time = 0.03\n");
  return t;
}

const std::vector<std::string> kThrown = {"particles[1].lattice.counts=[1,1,1]", "particles[1].velocity=[0,0,0.1]",
                                          "wall[1].point=[0,0,-10]"};

std::vector<std::string> thrown_with(const std::string& set) {
  std::vector<std::string> v = kThrown;
  v.push_back(set);
  return v;
}

TEST(Runner, HoldTimeNeedsTheConditionThroughout) {
  const double g = 9.81, v0 = 0.1, m = 2500 * 4.0 / 3.0 * M_PI * 1e-9;
  const double t_w = std::sqrt(2 * 2.0e-9 / m) / g, t_a = v0 / g;
  const double dt = 2e-6;
  {
    const RunResult run = run_case(thrown_grain(), "hold0", kThrown);
    const auto& st = run.r->state().stages[0];
    EXPECT_EQ(st.end_reason, "condition");
    EXPECT_NEAR(st.t_end, t_a - t_w, 3 * dt);
  }
  {
    const double hold = t_w;  // half the window
    const RunResult run =
        run_case(thrown_grain(), "hold1", thrown_with(fmt::format("stage[1].hold_time={:.17g}", hold)));
    const auto& st = run.r->state().stages[0];
    EXPECT_EQ(st.end_reason, "condition");
    EXPECT_NEAR(st.t_end, t_a - t_w + hold, 3 * dt);
  }
  {
    const double hold = 3 * t_w;  // longer than the window
    const RunResult run =
        run_case(thrown_grain(), "hold2", thrown_with(fmt::format("stage[1].hold_time={:.17g}", hold)));
    EXPECT_EQ(run.r->state().stages[0].end_reason, "max_time");
  }
}

TEST(Runner, MaxTimeEndsAStageWithAWarning) {
  std::string t = tiny();
  t += R"(
[[stage]]
name = "never"
wall_force_above = { wall = "floor", value = 1e9 }
max_time = 0.001
)";
  const RunResult run = run_case(t, "maxtime");
  EXPECT_EQ(run.r->state().stages[1].end_reason, "max_time");
  std::ifstream ev(std::filesystem::path(testing::TempDir()) / "granum_runner_test_maxtime" / "events.csv");
  std::stringstream ss;
  ss << ev.rdbuf();
  EXPECT_NE(ss.str().find("warning"), std::string::npos);
}

TEST(Runner, WritesOutputs) {
  const RunResult run = run_case(tiny(), "outputs");
  const auto dir = std::filesystem::path(testing::TempDir()) / "granum_runner_test_outputs";
  for (const char* f : {"run.json", "series.csv", "events.csv", "particles_final.csv", "checkpoints/final.ckpt"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream s(dir / "series.csv");
  std::string header;
  std::getline(s, header);
  EXPECT_EQ(header.rfind("time [s],step [-],kinetic_energy [J],rotational_energy [J],contacts [-],coordination [-]", 0),
            0u)
      << header;
  EXPECT_NE(header.find("wall.floor.fz [N]"), std::string::npos);
  EXPECT_NE(header.find("wall.floor.z [m]"), std::string::npos);
  std::size_t rows = 0;
  for (std::string line; std::getline(s, line);) ++rows;
  EXPECT_EQ(rows, 1000u / 10 + 1);  // every 10 steps, and step 0
}

}  // namespace
}  // namespace granum::app
