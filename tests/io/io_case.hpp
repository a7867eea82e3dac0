// The small case the I/O tests share: about 200 polydisperse spheres poured into a box of planes,
// a top plane driven by a simple force servo (controlled motion), a disk and a cylinder wall so
// that every wall kind appears in the output. Hertz-Mindlin + CDT rolling, mu = 0.5.
#pragma once
#include <algorithm>

#include "granum/core/rng.hpp"
#include "helpers.hpp"

namespace granum::test {

inline constexpr real_t kBox = 0.012;  // lateral box edge [m]
inline constexpr real_t kR = 0.0008;   // mean radius [m]

inline sim::Simulation pour_case_empty(bool extra_walls = false) {
  state::MaterialTable mt;
  mt.add(material(1e7, 0.3, 2500, 0.5, 0.5, 0.1));
  mt.add(rigid(0.5, 0.5, 0.1));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("hertz_mindlin");
  cfg.dt = 1e-5;
  cfg.domain.lo = {0, 0, 0};
  cfg.domain.hi = {kBox, kBox, 0.05};
  sim::Simulation s(mt, cfg);
  auto named = [](walls::Wall w, const char* name) {
    w.name = name;
    return w;
  };
  s.add_wall(named(plane({0, 0, 0}, {0, 0, 1}), "bottom"));
  s.add_wall(named(plane({0, 0, 0}, {1, 0, 0}), "xlo"));
  s.add_wall(named(plane({kBox, 0, 0}, {-1, 0, 0}), "xhi"));
  s.add_wall(named(plane({0, 0, 0}, {0, 1, 0}), "ylo"));
  s.add_wall(named(plane({0, kBox, 0}, {0, -1, 0}), "yhi"));
  walls::Wall top = named(plane({0, 0, 0.013}, {0, 0, -1}), "top");
  top.motion.kind = walls::MotionKind::controlled;
  top.motion.velocity = {0, 0, -0.15};
  s.add_wall(top);
  if (extra_walls) {
    walls::Wall d;
    d.name = "lid";
    d.kind = walls::WallKind::disk;
    d.material = 1;
    d.point = {0.5 * kBox, 0.5 * kBox, 0.045};
    d.normal = {0, 0, 1};
    d.radius = 0.004;
    s.add_wall(d);
    walls::Wall c;
    c.name = "drum";
    c.kind = walls::WallKind::cylinder;
    c.material = 1;
    c.point = {0.5 * kBox, 0.5 * kBox, 0.03};
    c.normal = {0, 0, 1};
    c.radius = 0.02;
    c.length = 0.01;
    s.add_wall(c);
  }
  return s;
}

// Grains on a jittered lattice, radii in [0.8, 1.2] kR, small random velocities.
inline void add_pour_grains(sim::Simulation& s, int n = 200) {
  CounterRng rng{42, 1, 0};
  const real_t h = 2.5 * kR;
  const int per = static_cast<int>(kBox / h);
  for (int k = 0; k < n; ++k) {
    const int ix = k % per, iy = (k / per) % per, iz = k / (per * per);
    state::ParticleInit p;
    p.radius = kR * rng.uniform(0.8, 1.2);
    p.x = {h * (ix + 0.5) + rng.uniform(-0.1, 0.1) * kR, h * (iy + 0.5) + rng.uniform(-0.1, 0.1) * kR, h * (iz + 0.5)};
    p.v = {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
    s.add_particle(p);
  }
}

// The servo the program would run between steps: drive the top plane towards a target load.
inline void servo(sim::Simulation& s) {
  walls::Wall& top = s.walls()[5];
  const real_t target = 0.05;  // [N], about twice the weight of the grains
  const real_t err = std::clamp(1.0 - std::fabs(top.force.z) / target, -1.0, 1.0);
  top.motion.velocity = {0, 0, -0.15 * err};
}

inline void run_servo(sim::Simulation& s, int steps) {
  for (int k = 0; k < steps; ++k) {
    s.step();
    servo(s);
  }
}

}  // namespace granum::test
