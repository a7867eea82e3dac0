// Parallel bonds through a checkpoint: a bonded cluster run N steps, checkpointed, restored into
// a used simulation and run M more steps is bitwise the run of N + M steps (grains and bond
// table), with bonds breaking both before and after the checkpoint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "granum/core/error.hpp"
#include "granum/core/rng.hpp"
#include "granum/io/checkpoint.hpp"
#include "helpers.hpp"

using namespace granum;
namespace fs = std::filesystem;

namespace {

constexpr real_t R = 1e-3;

sim::Simulation cluster() {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500, 0.5, 0.5));
  mt.add(test::rigid(0.5, 0.5));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.dt = 2e-7;
  cfg.reorder_every = 1;  // reorder the store at every rebuild: slots must be re-resolved by id
  sim::Simulation s(mt, cfg);
  s.add_wall(test::plane({0, 0, 0}, {0, 0, 1}));
  CounterRng rng{5, 1, 0};
  int id = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        s.add_particle({id++,
                        R,
                        0,
                        {a * 2 * R, b * 2 * R, R + 1e-4 + c * 2 * R},
                        {rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), -0.5},
                        {}});
  sim::BondParams bp;
  bp.kn = 1e12;
  bp.ks = 5e11;
  bp.lambda = 0.8;
  bp.tensile = {sim::StrengthKind::weibull, 3e5, 3};
  bp.shear = {sim::StrengthKind::normal, 5e5, 1e5};
  bp.seed = 9;
  s.create_bonds(bp, 1e-9);
  return s;
}

template <class T>
bool same(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_bitwise(const sim::Simulation& a, const sim::Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.n_owned(), pb.n_owned());
  for (std::size_t k = 0; k < pa.by_id().size(); ++k) {
    const auto sa = static_cast<std::size_t>(pa.by_id()[k]), sb = static_cast<std::size_t>(pb.by_id()[k]);
    EXPECT_EQ(std::memcmp(&pa.x[sa], &pb.x[sb], sizeof(Vec3)), 0) << "grain " << pa.id[sa];
    EXPECT_EQ(std::memcmp(&pa.v[sa], &pb.v[sb], sizeof(Vec3)), 0) << "grain " << pa.id[sa];
    EXPECT_EQ(std::memcmp(&pa.omega[sa], &pb.omega[sb], sizeof(Vec3)), 0) << "grain " << pa.id[sa];
  }
  const auto& ba = a.bonds();
  const auto& bb = b.bonds();
  EXPECT_TRUE(same(ba.id_i, bb.id_i) && same(ba.id_j, bb.id_j));
  EXPECT_TRUE(same(ba.load, bb.load));
  EXPECT_TRUE(same(ba.intact, bb.intact) && same(ba.mode, bb.mode) && same(ba.break_step, bb.break_step));
  EXPECT_TRUE(same(ba.sigma_c, bb.sigma_c) && same(ba.tau_c, bb.tau_c));
}

TEST(BondCheckpoint, RestartIsBitwise) {
  const fs::path dir = fs::temp_directory_path() / ("granum_bond_ckpt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  sim::Simulation ref = cluster();
  ASSERT_EQ(ref.bonds().size(), 3u * 3 * 3 + 4 * 2 * 3 + 4 * 3 * 2);
  ref.run(300);
  io::write_checkpoint(dir / "b.ckpt", ref, {});
  const auto broken_at_ckpt = ref.bonds().size() - static_cast<std::size_t>(ref.bond_counts().intact);
  ref.run(2700);
  sim::Simulation b = cluster();
  b.run(10);  // a used simulation: its grains and bonds are replaced
  io::restore_checkpoint(dir / "b.ckpt", b);
  b.run(2700);
  expect_bitwise(ref, b);
  const auto c = ref.bond_counts();
  EXPECT_GT(broken_at_ckpt, 0u);  // not trivial: bonds broke before and after the checkpoint
  EXPECT_GT(static_cast<std::size_t>(c.tension + c.shear), broken_at_ckpt);
  EXPECT_GT(c.intact, 0);
  fs::remove_all(dir);
}

}  // namespace
