// Energy balance of a plate compression with dissipation (docs/crush.md): a 3 x 3 x 3 block of
// spheres (tests/program/cases/crush_packing.toml) compressed fast between two plates with a
// dashpot (tsuji, e = 0.3) and no friction. The plate work, integrated per step as the crushing
// test does, must equal the elastic energy in the contacts (measure::contact_energy, the function
// under test) plus the kinetic energy plus the energy the normal dashpots took, integrated here
// independently of both from each contact's damping force and normal velocity:
//   D = sum over steps and touching rows of -F_d v_n dt,  F_d = F . n - F_el(delta)  (Hertz),
// v_n the relative normal velocity the kernel used (the half-step velocity of velocity Verlet,
// v_end - dt/2 F/m). Within 2 % (issue 9, "Energy balance"), with D more than 10 % of the work
// (measured: 15.7 %, balance closed to 0.56 %).
#include <gtest/gtest.h>

#include <cmath>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/contact/normal/hertz.hpp"
#include "granum/measure/contact_energy.hpp"

using namespace granum;

namespace {

struct Balance {
  double work = 0, dissipated = 0, stored = 0, kinetic = 0;
};

Balance compress(real_t speed, real_t travel) {
  app::CaseConfig c = app::load_case(std::string(GRANUM_PROGRAM_TEST_DIR) + "/cases/crush_packing.toml",
                                     {"contact.damping=tsuji", "material[1].restitution=0.3"});
  app::BuiltCase b = app::build_case(c);
  sim::Simulation& sim = *b.sim;
  const int top = b.walls.at("top").front(), bot = b.walls.at("bottom").front();
  auto& w = sim.walls();
  // the plates start 0.5 mm (top) and 1 mm (bottom) from the block; both move at speed / 2
  for (int k : {top, bot}) {
    w[static_cast<std::size_t>(k)].motion.kind = walls::MotionKind::constant;
    w[static_cast<std::size_t>(k)].motion.velocity = 0.5 * speed * w[static_cast<std::size_t>(k)].normal;
  }
  sim.compute_forces();
  Balance out;
  Vec3 f_prev[2] = {w[static_cast<std::size_t>(top)].force, w[static_cast<std::size_t>(bot)].force};
  Vec3 x_prev[2] = {w[static_cast<std::size_t>(top)].displacement, w[static_cast<std::size_t>(bot)].displacement};
  const auto& p = sim.particles();
  const double dt = sim.dt();
  const auto steps = static_cast<std::int64_t>(travel / speed / dt);
  for (std::int64_t s = 0; s < steps; ++s) {
    sim.step();
    int m = 0;
    for (int k : {top, bot}) {  // the plate work, as CrushLab::integrate
      const walls::Wall& wall = w[static_cast<std::size_t>(k)];
      out.work -= 0.5 * dot(f_prev[m] + wall.force, wall.displacement - x_prev[m]);
      f_prev[m] = wall.force;
      x_prev[m] = wall.displacement;
      ++m;
    }
    auto v_half = [&](std::size_t k) { return p.v[k] - (0.5 * dt * p.inv_mass[k]) * p.force[k]; };
    const auto& pc = sim.pair_contacts();
    const std::vector<index_t> row_i = pc.first_grains();
    for (std::size_t r = 0; r < pc.size(); ++r) {
      if (!pc.touching[r]) continue;
      const auto i = static_cast<std::size_t>(row_i[r]), j = static_cast<std::size_t>(pc.j[r]);
      const Vec3 d = p.x[i] - p.x[j];
      const Vec3 n = d / norm(d);
      contact::ContactGeometry g;
      g.delta = sim.pair_overlap(r);
      g.r_eff = contact::effective_radius_mass(p.radius[i], p.radius[j], p.mass[i], p.mass[j]).r_eff;
      const double f_el = contact::Hertz::evaluate(g, sim.pair(p.material[i], p.material[j])).f_el;
      const double f_d = dot(pc.f[r], n) - f_el;
      out.dissipated -= f_d * dot(v_half(i) - v_half(j), n) * dt;
    }
    const auto& wc = sim.wall_contacts();
    for (std::size_t r = 0; r < wc.size(); ++r) {
      if (!wc.touching[r]) continue;
      const auto k = static_cast<std::size_t>(wc.p[r]);
      const walls::Wall& wall = w[static_cast<std::size_t>(wc.w[r])];
      Vec3 n;
      wall.gap(p.x[k], p.radius[k], n);
      contact::ContactGeometry g;
      g.delta = wc.overlap[r];
      g.r_eff = p.radius[k];
      const double f_el = contact::Hertz::evaluate(g, sim.wall_pair(wc.w[r], p.material[k])).f_el;
      const double f_d = dot(wc.f[r], n) - f_el;
      out.dissipated -= f_d * dot(v_half(k) - wall.velocity, n) * dt;
    }
  }
  out.stored = measure::contact_energy(sim).total();
  out.kinetic = sim.kinetic_energy() + sim.rotational_energy();
  return out;
}

}  // namespace

TEST(CrushEnergy, PlateWorkIsStoredPlusKineticPlusDashpotDissipation) {
  // 0.5 m/s: the plates hit the block, waves run through it and the dashpots take a large share
  const real_t speed = 0.5;
  const Balance b = compress(speed, 1.5e-3 + 1e-4);  // the gaps, then s = 0.1 mm
  std::printf(
      "[crush energy] W = %.6g J, E_contact = %.6g J, E_kin = %.6g J, D_dashpot = %.6g J, "
      "(W - E - K - D) / W = %.3g\n",
      b.work, b.stored, b.kinetic, b.dissipated, (b.work - b.stored - b.kinetic - b.dissipated) / b.work);
  ASSERT_GT(b.work, 0);
  // the test means something only if the dashpots took more than the tolerance: without D the
  // balance would be off by D / W (measured 0.157)
  EXPECT_GT(b.dissipated, 0.1 * b.work);
  EXPECT_NEAR((b.stored + b.kinetic + b.dissipated) / b.work, 1.0, 0.02);
}
