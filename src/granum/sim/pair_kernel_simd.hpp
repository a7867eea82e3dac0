// The vectorised contact kernels: the pair rows and the plane and cylinder wall rows of
// sim/contact_forces.cpp evaluated a SIMD vector at a time (Highway, run-time dispatch: the widest
// instruction set the CPU has, e.g. AVX-512, AVX2, SSE4).
//
// Each lane performs the operations of the scalar row, the same ones in the same order
// (contact/contact_law.hpp, geometry.hpp, normal/hertz.hpp, tangential/mindlin.hpp,
// rolling/cdt.hpp), with -ffp-contract=off: IEEE addition, multiplication, division and square
// root round the same in a vector lane as in a scalar register, so every width gives the scalar
// result bit for bit. The scalar branches become masks: both sides are computed and the row's
// side is selected, except that a side no lane of the vector takes is skipped. Rows that do not
// touch get exactly what the scalar loop leaves in them: +0 force, torques and history.
//
// Laws with a vector kernel: hertz normal, any damping (it only sets gamma), mindlin tangential,
// cdt or no rolling: the `hertz_mindlin` preset and its variants. Other laws run the scalar loop.
// GRANUM_SIMD=off in the environment turns the kernel off (the scalar loop then runs every law).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granum/contact/geometry.hpp"
#include "granum/core/domain.hpp"
#include "granum/state/material.hpp"
#include "granum/walls/wall.hpp"

namespace granum::sim {

enum class SimdPairLaw { none, hertz_mindlin_cdt, hertz_mindlin_no_rolling };

// Per material pair, the parameters the kernel reads, kPairFields doubles a pair (indexed
// mat_i * n_materials + mat_j, like Simulation::pairs_).
inline constexpr int kPairFields = 8;
enum PairField { pf_E = 0, pf_G, pf_gamma, pf_mu, pf_mu_roll, pf_limit };
std::vector<real_t> simd_pair_table(const std::vector<state::PairParams>& pairs);

struct PairKernelRows {
  // Rows r of a chunk starting at row chunk_first: their first slots i[r - chunk_first] and the
  // torques on i, t_i[r - chunk_first] (+0 for rows that do not touch), are buffers of the chunk;
  // the other arrays are indexed by r.
  const index_t* i = nullptr;
  std::size_t chunk_first = 0;
  const index_t* j = nullptr;
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;
  const Vec3* omega = nullptr;
  const real_t* radius = nullptr;
  const real_t* mass = nullptr;
  const real_t* inv_inertia = nullptr;
  // radius, mass and inv_inertia of each slot side by side, 3 doubles a slot (read like a Vec3
  // row instead of by three gathers); optional: without it the kernel reads the arrays above
  const real_t* props = nullptr;
  const int* material = nullptr;
  int n_materials = 1;
  int uniform_pair = -1;               // >= 0: every row's pair is this one (all grains of one material)
  const real_t* pair_table = nullptr;  // simd_pair_table()
  Vec3* xi = nullptr;                  // history, read and written
  Vec3* f = nullptr;
  Vec3* t_i = nullptr;
  Vec3* t_j = nullptr;
  std::uint8_t* touching = nullptr;
  real_t dt = 0;
  Domain dom;
};

// Evaluates rows [begin, end) a vector at a time, the last vector overlapping the one before it
// where the rows are not a whole number of vectors, and returns end, or begin if the block is
// shorter than a vector (the caller then evaluates it with the scalar row). max_ratio is raised to
// the largest delta / min(R_i, R_j) of the touching rows done.
std::size_t pair_kernel_simd(SimdPairLaw law, const PairKernelRows& rows, std::size_t begin, std::size_t end,
                             real_t& max_ratio);

// The wall rows (Simulation::wall_forces) for plane and cylinder walls; a vector of rows with a
// disk or sphere wall is left to the scalar row. wall_table: fill_simd_wall_table(), refreshed
// each step (the wall velocities change); pair_table: simd_pair_table(wall_pairs_).
inline constexpr int kWallFields = 16;
enum WallField { wf_kind = 0, wf_point = 1, wf_normal = 4, wf_radius = 7, wf_length = 8, wf_velocity = 9 };
void fill_simd_wall_table(const std::vector<walls::Wall>& walls, std::vector<real_t>& table);

struct WallKernelRows {
  const index_t* p = nullptr;  // grain slot
  const int* w = nullptr;      // wall index
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;
  const Vec3* omega = nullptr;
  const real_t* radius = nullptr;
  const real_t* mass = nullptr;
  const real_t* inv_inertia = nullptr;
  const real_t* props = nullptr;  // as PairKernelRows::props
  const int* material = nullptr;
  int n_materials = 1;
  const real_t* wall_table = nullptr;
  const real_t* pair_table = nullptr;  // per wall x material
  Vec3* xi = nullptr;
  Vec3* f = nullptr;
  Vec3* t = nullptr;
  Vec3* x_c = nullptr;
  real_t* overlap = nullptr;
  std::uint8_t* touching = nullptr;
  real_t dt = 0;
};

// Rows [begin, end) as pair_kernel_simd; returns the first row it left: end, or the first row of a
// vector with a disk or sphere wall, or begin if fewer than a vector remain (the caller evaluates
// some rows with the scalar row and calls again).
std::size_t wall_kernel_simd(SimdPairLaw law, const WallKernelRows& rows, std::size_t begin, std::size_t end,
                             real_t& max_ratio);

// The instruction set the kernel dispatches to on this CPU (e.g. "AVX3", "AVX2"), or "off".
const char* simd_target();
// False when GRANUM_SIMD=off (or 0) is set in the environment.
bool simd_enabled();

}  // namespace granum::sim
