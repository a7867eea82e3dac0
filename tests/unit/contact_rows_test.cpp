// The pair rows key their history by the ids of their slots' grains (sim/contact_table.hpp). When
// grains are removed (a leveling), the rows must keep naming the right grains until the rebuild:
// the survivors' pairs keep their history bit for bit, the removed grains' pairs are gone, and
// every touching row still overlaps. Checked on a sheared pile of Hertz-Mindlin grains against the
// history saved before the removal.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "granum/core/rng.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {

sim::Simulation sheared_pile() {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500, 0.5, 0.5, 0.05));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("hertz_mindlin");
  cfg.dt = 1e-6;
  cfg.skin = 2e-4;
  sim::Simulation s(mt, cfg);
  CounterRng rng{7, 0, 0};
  const real_t R = 1e-3, a = 1.998e-3;  // spacing below 2 R: every lattice neighbour touches
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        state::ParticleInit p;
        p.radius = R * rng.uniform(0.9995, 1.0005);
        p.x = {i * a, j * a, k * a};
        p.v = {rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4)};
        p.omega = {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)};
        s.add_particle(p);
      }
  return s;
}

using Key = std::pair<ident_t, ident_t>;

std::map<Key, contact::ContactHistory> history(const sim::Simulation& s) {
  std::map<Key, contact::ContactHistory> m;
  for (const auto& h : s.saved_pair_history()) m[{h.a, h.b}] = h.h;
  return m;
}

bool same(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

}  // namespace

TEST(ContactRows, RemovingGrainsKeepsTheOtherPairsHistory) {
  sim::Simulation s = sheared_pile();
  s.run(50);
  const auto before = history(s);
  ASSERT_GT(before.size(), 50u);
  const std::set<ident_t> gone{0, 21, 22, 63};  // a corner, two inner grains, the last slot
  std::size_t nonzero = 0, kept = 0;
  for (const auto& [k, h] : before) {
    nonzero += norm(h.xi) > 0;
    kept += !gone.count(k.first) && !gone.count(k.second);
  }
  ASSERT_GT(nonzero, before.size() / 2);  // the pile was sheared: the histories are not trivial
  s.remove_particles({gone.begin(), gone.end()});

  // Before any step: the rows name the survivors' pairs, with the history they had.
  const auto after = history(s);
  EXPECT_EQ(after.size(), kept);
  EXPECT_EQ(s.contact_count(), static_cast<std::int64_t>(kept));
  for (const auto& [k, h] : after) {
    EXPECT_FALSE(gone.count(k.first) || gone.count(k.second)) << k.first << " " << k.second;
    ASSERT_TRUE(before.count(k)) << k.first << " " << k.second;
    EXPECT_TRUE(same(h.xi, before.at(k).xi) && same(h.m_roll, before.at(k).m_roll)) << k.first << " " << k.second;
  }
  const auto& p = s.particles();
  const auto& pc = s.pair_contacts();
  const std::vector<index_t> row_i = pc.first_grains();
  for (std::size_t r = 0; r < pc.size(); ++r) {
    if (!pc.touching[r]) continue;
    const auto i = static_cast<std::size_t>(row_i[r]), j = static_cast<std::size_t>(pc.j[r]);
    ASSERT_LT(i, p.size());
    ASSERT_LT(j, p.size());
    EXPECT_LT(norm(p.x[i] - p.x[j]), p.radius[i] + p.radius[j]);  // the same grains as before
  }

  // The next step rebuilds the rows: still the survivors' pairs, each overlapping.
  s.step();
  for (const auto& [k, h] : history(s)) EXPECT_FALSE(gone.count(k.first) || gone.count(k.second));
  const std::vector<index_t> row_i2 = s.pair_contacts().first_grains();
  for (std::size_t r = 0; r < s.pair_contacts().size(); ++r) {
    if (!s.pair_contacts().touching[r]) continue;
    const auto i = static_cast<std::size_t>(row_i2[r]), j = static_cast<std::size_t>(s.pair_contacts().j[r]);
    EXPECT_LT(norm(p.x[i] - p.x[j]), p.radius[i] + p.radius[j]);
  }
}

namespace {

// Wall rows are made for every wall, however many there are: a grain resting on the 70th plane
// carries its weight there (the rows once stopped at 64 walls, and the grain fell through).
TEST(ContactRows, AGrainRestsOnTheSeventiethWall) {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500, 0.3, 0.5, 0));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("hertz_mindlin");
  cfg.dt = 1e-6;
  cfg.gravity = {0, 0, -9.81};
  sim::Simulation s(mt, cfg);
  for (int w = 0; w < 70; ++w) {
    walls::Wall wall;
    wall.name = "plane" + std::to_string(w);
    wall.kind = walls::WallKind::plane;
    wall.point = {0, 0, w < 69 ? -1.0 - w : 0.0};  // only the last one is near the grain
    wall.normal = {0, 0, 1};
    s.add_wall(wall);
  }
  const real_t R = 1e-3;
  state::ParticleInit p;
  p.radius = R;
  p.x = {0, 0, 1.02 * R};
  s.add_particle(p);
  s.run(40000);  // 0.04 s: it falls 20 um, bounces and comes to rest
  const real_t m = s.particles().mass[0];
  EXPECT_GT(s.particles().x[0].z, 0.99 * R);
  EXPECT_LT(s.particles().x[0].z, R);
  EXPECT_NEAR(s.walls()[69].force.z, -m * 9.81, 0.02 * m * 9.81);
}

}  // namespace
