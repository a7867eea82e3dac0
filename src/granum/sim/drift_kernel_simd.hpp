// The vectorised half steps of velocity Verlet, a SIMD vector of grains at a time (Highway,
// run-time dispatch, as sim/pair_kernel_simd.hpp):
// - the first half (Simulation::first_half): half kick, drift, rotation of the orientation,
//   periodic wrap and the largest displacement since the last rebuild;
// - the closing half kick (the second half, in Simulation::gather): v and omega from the summed
//   force and torque, the largest |v|^2 and the non-finite check of the blow-up detection.
//
// Each lane performs the scalar loop's operations in the same order (integrate/velocity_verlet.hpp,
// core/quat.hpp rotate_by, core/domain.hpp wrap and separation), so every width gives the
// scalar result bit for bit. A vector with a grain whose half rotation angle per step exceeds
// 1e-3 rad (rotate_by's trigonometric branch) rotates those orientations with rotate_by itself.
#pragma once
#include <cstddef>

#include "granum/core/domain.hpp"
#include "granum/core/quat.hpp"

namespace granum::sim {

// A position at the last rebuild about a reference point, in single precision (Simulation::rebuild).
struct Vec3f {
  float x, y, z;
};

struct DriftRows {
  Vec3* v = nullptr;
  Vec3* omega = nullptr;
  Vec3* x = nullptr;
  Quat* q = nullptr;
  const Vec3* force = nullptr;
  const Vec3* torque = nullptr;
  const real_t* inv_mass = nullptr;
  const real_t* inv_inertia = nullptr;
  // The positions at the last rebuild, as doubles or as floats about x_ref (x_ref + x0); both null:
  // no displacement tracking.
  const Vec3* x_at_rebuild = nullptr;
  const Vec3f* x_at_rebuild_f = nullptr;
  Vec3 x_ref{};
  real_t dt = 0;
  Domain dom;
};

// Grains [begin, end) in whole vectors; returns the first grain left for the scalar loop (fewer
// than a vector) and raises maxd2 to the largest squared displacement of the grains done.
std::size_t drift_kernel_simd(const DriftRows& rows, std::size_t begin, std::size_t end, real_t& maxd2);

struct KickRows {
  Vec3* v = nullptr;
  Vec3* omega = nullptr;
  const Vec3* x = nullptr;
  const Vec3* force = nullptr;
  const Vec3* torque = nullptr;
  const real_t* inv_mass = nullptr;
  const real_t* inv_inertia = nullptr;
  real_t dt = 0;
};

// The closing half kick of grains [begin, end) in whole vectors: v += (dt/2 / m) F,
// omega += (dt/2 / I) T; vmax2 is raised to the largest |v|^2 after it (std::max: a NaN |v|^2 leaves
// it), bad set when a grain's x, v or omega is not finite. Returns the first grain left for the
// scalar loop (fewer than a vector).
std::size_t kick_kernel_simd(const KickRows& rows, std::size_t begin, std::size_t end, real_t& vmax2, int& bad);

}  // namespace granum::sim
