// The sphere wall (walls/wall.hpp): gap, normal and contact point against hand-computed values,
// and a grain bouncing inside it (elastic: speed kept; it never leaves the sphere).
#include <gtest/gtest.h>

#include <cmath>

#include "granum/walls/wall.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {
walls::Wall sphere(Vec3 c, real_t radius) {
  walls::Wall w;
  w.name = "container";
  w.kind = walls::WallKind::sphere;
  w.point = c;
  w.radius = radius;
  w.material = 1;
  return w;
}
}  // namespace

TEST(SphereWall, GapNormalAndContactPoint) {
  // centre (1, 2, 3), R_s = 2; grain of radius 0.5 at distance 1.6 along (3, 0, 4)/5:
  // g = 2 - 1.6 - 0.5 = -0.1, n = -(0.6, 0, 0.8), contact point c + 2 (0.6, 0, 0.8)
  const walls::Wall w = sphere({1, 2, 3}, 2);
  const Vec3 x = Vec3{1, 2, 3} + 1.6 * Vec3{0.6, 0, 0.8};
  Vec3 n;
  const real_t g = w.gap(x, 0.5, n);
  EXPECT_NEAR(g, -0.1, 1e-14);
  EXPECT_NEAR(n.x, -0.6, 1e-15);
  EXPECT_NEAR(n.y, 0.0, 1e-15);
  EXPECT_NEAR(n.z, -0.8, 1e-15);
  // the contact point the engine forms, x - (r - delta/2) n, lies half the overlap inside the surface
  const real_t delta = -g;
  const Vec3 xc = x - (0.5 - 0.5 * delta) * n;
  EXPECT_NEAR(norm(xc - Vec3{1, 2, 3}), 2 + 0.5 * delta, 1e-14);
  EXPECT_NEAR(xc.x, 1 + (2.05) * 0.6, 1e-14);
  EXPECT_NEAR(xc.z, 3 + (2.05) * 0.8, 1e-14);
  // apart: distance 1 from the centre, gap 2 - 1 - 0.5 = 0.5
  EXPECT_NEAR(w.gap(Vec3{1, 3, 3}, 0.5, n), 0.5, 1e-15);
  EXPECT_NEAR(n.y, -1.0, 1e-15);
  // at the centre: no direction, no contact (gap R_s - r)
  EXPECT_NEAR(w.gap(Vec3{1, 2, 3}, 0.5, n), 1.5, 1e-15);
  EXPECT_EQ(norm2(n), 0.0);
}

TEST(SphereWall, GrainBouncesInsideAndKeepsItsSpeed) {
  // Elastic linear contact, no gravity, no friction: a grain shot off-centre bounces around the
  // inside of the sphere; |v| after the bounces equals the initial speed (energy conservation) and
  // the overlap stays small (it never escapes).
  state::MaterialTable mats;
  state::Material m = test::material(1e7, 0.25, 2500, 1.0, 0.0);
  m.k_n = 1e5;
  mats.add(m);
  mats.add(test::rigid(1.0, 0.0));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.domain.lo = {-1, -1, -1};
  cfg.domain.hi = {1, 1, 1};
  cfg.gravity = {};
  const real_t r = 0.01, mass = 2500 * 4.0 / 3.0 * pi * r * r * r;
  cfg.dt = pi * std::sqrt(mass / 1e5) / 50;
  sim::Simulation s(mats, cfg);
  s.add_wall(sphere({0, 0, 0}, 0.1));
  state::ParticleInit in;
  in.radius = r;
  in.x = {0.02, 0.01, 0};
  in.v = {1.0, 0.3, 0.2};
  s.add_particle(in);
  const real_t v0 = norm(in.v);
  int bounces = 0;
  bool touching = false;
  real_t worst = 0;
  for (int k = 0; k < 40000; ++k) {
    s.step();
    const bool t = s.wall_contact_count() > 0;
    if (t && !touching) ++bounces;
    touching = t;
    worst = std::max(worst, norm(s.particles().x[0]) + r - 0.1);
  }
  for (int k = 0; k < 1000 && s.wall_contact_count() > 0; ++k) s.step();  // end outside a contact
  EXPECT_GE(bounces, 5);
  EXPECT_EQ(s.wall_contact_count(), 0);
  // velocity Verlet does not conserve energy exactly across the switch-on and off of a contact;
  // the error per impact is of order (dt / t_c)^2 (2.5e-3 at 50 steps per contact, usually far
  // less as the errors at the start and end mostly cancel)
  EXPECT_NEAR(norm(s.particles().v[0]), v0, 1e-4 * v0);
  // peak overlap of a head-on linear impact: v sqrt(m/k)
  EXPECT_LT(worst, 1.01 * v0 * std::sqrt(mass / 1e5));
  EXPECT_GT(worst, 0.0);
}
