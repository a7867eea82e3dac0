// Checkpoints: a restarted run continues bitwise; corrupt, truncated and foreign files are
// refused with granum::FileFormatError and never crash.
#include <gtest/gtest.h>

#include <omp.h>
#include <unistd.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "granum/core/error.hpp"
#include "granum/io/checkpoint.hpp"
#include "io_case.hpp"

using namespace granum;
namespace fs = std::filesystem;

namespace {

constexpr int kBefore = 3500, kAfter = 1500;

fs::path temp_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("granum_io_") + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Compares two runs grain by grain (by id), bit for bit; reports the first difference.
void expect_bitwise(const sim::Simulation& a, const sim::Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.n_owned(), pb.n_owned());
  EXPECT_TRUE(same_bits(a.time(), b.time()));
  EXPECT_EQ(a.step_count(), b.step_count());
  int bad = 0;
  for (std::size_t k = 0; k < pa.by_id().size(); ++k) {
    const auto sa = static_cast<std::size_t>(pa.by_id()[k]), sb = static_cast<std::size_t>(pb.by_id()[k]);
    ASSERT_EQ(pa.id[sa], pb.id[sb]);
    const bool ok = same_bits(pa.x[sa], pb.x[sb]) && same_bits(pa.v[sa], pb.v[sb]) &&
                    same_bits(pa.omega[sa], pb.omega[sb]) && same_bits(pa.q[sa], pb.q[sb]) &&
                    same_bits(pa.force[sa], pb.force[sb]) && same_bits(pa.torque[sa], pb.torque[sb]);
    if (!ok && bad++ < 3)
      ADD_FAILURE() << "grain " << pa.id[sa] << " differs: z " << pa.x[sa].z << " vs " << pb.x[sb].z << ", vz "
                    << pa.v[sa].z << " vs " << pb.v[sb].z;
  }
  EXPECT_EQ(bad, 0) << "grains not bitwise identical";
  ASSERT_EQ(a.walls().size(), b.walls().size());
  for (std::size_t w = 0; w < a.walls().size(); ++w) {
    EXPECT_TRUE(same_bits(a.walls()[w].point, b.walls()[w].point)) << a.walls()[w].name;
    EXPECT_TRUE(same_bits(a.walls()[w].force, b.walls()[w].force)) << a.walls()[w].name;
  }
}

class CheckpointRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = temp_dir("ckpt");
    file_ = dir_ / "run.ckpt";
    meta_.case_path = "cases/pour.toml";
    meta_.case_text = "[run]\nname = \"pour\"\n\xce\xb1 = 1\n";  // any bytes
    meta_.overrides = {"run.dt=1e-5", "walls.top.servo=0.05"};
    meta_.seed = 0x123456789abcdefULL;
    meta_.runner_state = {0, 1, 2, 255, 0, 7};
    ref_ = new sim::Simulation(test::pour_case_empty(true));
    test::add_pour_grains(*ref_);
    test::run_servo(*ref_, kBefore);
    io::write_checkpoint(file_, *ref_, meta_);
    contacts_at_ckpt_ = ref_->contact_count();
    top_fz_at_ckpt_ = ref_->walls()[5].force.z;
    test::run_servo(*ref_, kAfter);
  }
  static void TearDownTestSuite() {
    delete ref_;
    fs::remove_all(dir_);
  }
  static inline fs::path dir_, file_;
  static inline io::CheckpointMeta meta_;
  static inline sim::Simulation* ref_ = nullptr;
  static inline std::int64_t contacts_at_ckpt_ = 0;
  static inline real_t top_fz_at_ckpt_ = 0;
};

TEST_F(CheckpointRun, TheCaseIsNotTrivial) {
  // the checkpoint must fall in the middle of real contact work for the test to mean something
  EXPECT_GT(contacts_at_ckpt_, 100);
  EXPECT_GT(std::fabs(top_fz_at_ckpt_), 0.0) << "the top plane should touch the grains at the checkpoint";
  EXPECT_GT(ref_->wall_contact_count(), 20);
  EXPECT_GT(std::fabs(ref_->walls()[5].force.z), 0.0) << "the top plane should touch the grains";
  EXPECT_GT(ref_->diagnostics().rebuilds, 20) << "the store should have been reordered";
}

TEST_F(CheckpointRun, MetaRoundTrips) {
  const io::CheckpointMeta m = io::read_checkpoint_meta(file_);
  EXPECT_EQ(m.case_path, meta_.case_path);
  EXPECT_EQ(m.case_text, meta_.case_text);
  EXPECT_EQ(m.overrides, meta_.overrides);
  EXPECT_EQ(m.seed, meta_.seed);
  EXPECT_EQ(m.runner_state, meta_.runner_state);
}

TEST_F(CheckpointRun, RestartIntoEmptySimulationIsBitwise) {
  sim::Simulation b = test::pour_case_empty(true);
  io::restore_checkpoint(file_, b);
  EXPECT_EQ(b.step_count(), kBefore);
  EXPECT_EQ(b.particles().n_owned(), 200u);
  test::run_servo(b, kAfter);
  expect_bitwise(*ref_, b);
}

TEST_F(CheckpointRun, RestartIntoUsedSimulationIsBitwise) {
  // the program may build the case with its own packing, even step it, before restoring
  sim::Simulation b = test::pour_case_empty(true);
  test::add_pour_grains(b, 150);
  test::run_servo(b, 50);
  io::restore_checkpoint(file_, b);
  test::run_servo(b, kAfter);
  expect_bitwise(*ref_, b);
}

TEST_F(CheckpointRun, CheckpointOfRestartMatchesReference) {
  // restore, run, checkpoint: the same bytes as a checkpoint of the uninterrupted run
  sim::Simulation b = test::pour_case_empty(true);
  io::restore_checkpoint(file_, b);
  test::run_servo(b, kAfter);
  io::write_checkpoint(dir_ / "b.ckpt", b, meta_);
  io::write_checkpoint(dir_ / "a.ckpt", *ref_, meta_);
  EXPECT_TRUE(slurp(dir_ / "a.ckpt") == slurp(dir_ / "b.ckpt"));
}

TEST_F(CheckpointRun, CheckpointRightAfterRestoreIsTheSameFile) {
  sim::Simulation b = test::pour_case_empty(true);
  io::restore_checkpoint(file_, b);
  io::write_checkpoint(dir_ / "again.ckpt", b, meta_);
  EXPECT_TRUE(slurp(dir_ / "again.ckpt") == slurp(file_));
}

TEST_F(CheckpointRun, RestartWithAnotherThreadCountIsBitwise) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(before == 1 ? 2 : 1);
  sim::Simulation b = test::pour_case_empty(true);
  io::restore_checkpoint(file_, b);
  test::run_servo(b, kAfter);
  omp_set_num_threads(before);
  expect_bitwise(*ref_, b);
}

TEST_F(CheckpointRun, RefusesAnotherCase) {
  sim::Simulation few = test::pour_case_empty(false);  // two walls fewer
  EXPECT_THROW(io::restore_checkpoint(file_, few), FileFormatError);
  state::MaterialTable mt;
  mt.add(test::material(1e7, 0.3, 2500));
  sim::SimulationConfig cfg;
  cfg.dt = 1e-5;
  sim::Simulation one(mt, cfg);
  try {
    io::restore_checkpoint(file_, one);
    FAIL() << "no exception";
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("does not match"), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointRun, TruncatedAtAnyOffsetIsRefused) {
  const std::string good = slurp(file_);
  const fs::path bad = dir_ / "truncated.ckpt";
  // every offset in the header and the first sections, then a spread over the rest
  std::vector<std::size_t> cuts;
  for (std::size_t k = 0; k < std::min<std::size_t>(good.size(), 400); ++k) cuts.push_back(k);
  for (std::size_t k = 400; k < good.size(); k += 211) cuts.push_back(k);
  cuts.push_back(good.size() - 1);
  for (std::size_t cut : cuts) {
    spit(bad, good.substr(0, cut));
    sim::Simulation b = test::pour_case_empty(true);
    EXPECT_THROW(io::restore_checkpoint(bad, b), FileFormatError) << "cut at " << cut;
    EXPECT_THROW(io::read_checkpoint_meta(bad), FileFormatError) << "cut at " << cut;
  }
}

TEST_F(CheckpointRun, FlippedBytesAreRefused) {
  const std::string good = slurp(file_);
  const fs::path bad = dir_ / "flipped.ckpt";
  CounterRng rng{7, 0, 0};
  for (int t = 0; t < 300; ++t) {
    std::string s = good;
    const auto at =
        t < 40 ? static_cast<std::size_t>(t) : static_cast<std::size_t>(rng.uniform() * static_cast<double>(s.size()));
    s[at] = static_cast<char>(s[at] ^ (1 << (t % 8)));
    spit(bad, s);
    sim::Simulation b = test::pour_case_empty(true);
    EXPECT_THROW(io::restore_checkpoint(bad, b), FileFormatError) << "byte " << at;
  }
}

TEST_F(CheckpointRun, ForeignFilesAreRefusedWithClearMessages) {
  const std::string good = slurp(file_);
  const fs::path bad = dir_ / "foreign.ckpt";
  auto message = [&](const std::string& contents) {
    spit(bad, contents);
    try {
      io::read_checkpoint_meta(bad);
    } catch (const FileFormatError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message("").find("empty"), std::string::npos);
  EXPECT_NE(message("# granum case\n[run]\n").find("not a granum checkpoint"), std::string::npos);
  std::string wrong_magic = good;
  wrong_magic[6] = 'X';
  EXPECT_NE(message(wrong_magic).find("not a granum checkpoint"), std::string::npos);
  std::string v4 = good;  // a future format version (this granum writes 3 and reads 1 to 3)
  v4[8] = 4;
  EXPECT_NE(message(v4).find("version 4"), std::string::npos) << message(v4);
  EXPECT_NE(message(good.substr(0, good.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(message(good + "x").find("unexpected bytes"), std::string::npos);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_NE(message(flipped).find("checksum"), std::string::npos);
  EXPECT_THROW(io::read_checkpoint_meta(dir_ / "does_not_exist.ckpt"), FileFormatError);
}

TEST(Checkpoint, EmptySimulationRoundTrips) {
  const fs::path dir = temp_dir("ckpt_empty");
  sim::Simulation a = test::pour_case_empty(false);
  io::write_checkpoint(dir / "e.ckpt", a, {});
  sim::Simulation b = test::pour_case_empty(false);
  io::restore_checkpoint(dir / "e.ckpt", b);
  EXPECT_EQ(b.particles().n_owned(), 0u);
  a.run(10);
  b.run(10);
  expect_bitwise(a, b);
  fs::remove_all(dir);
}

}  // namespace
