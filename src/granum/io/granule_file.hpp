// Granule files: a built granule (generate/granule.hpp) as granum particle CSV with a commented
// header, so that `[[particles]] file = ...` loads it as it is and calibration crushes the same
// granule many times (docs/models/granule_builder.md).
//
//   # granum granule 1
//   # diameter_m = 0.002            container diameter D [m]
//   # porosity = 0.4001             realised, 1 - V_grains / V_sphere [-]
//   # porosity_target = 0.4         [-]
//   # seed = 7
//   # count = 22000                 primaries (rows below)
//   # coordination = 0.2            touching pairs x 2 / N [-]
//   # gap_tolerance = 0.01          bond pairs: gap <= tol * min(r_i, r_j) [-]
//   # bond_pairs = 51000
//   # max_overlap = 0.0004          largest overlap of a pair or with the container / min radius [-]
//   id,radius,material,x,y,z        [-], [m], name, [m] (container centre at the origin)
// Numbers are written in the shortest form that reads back to the same double. max_overlap is
// optional on reading (files written before it was recorded have none): a case that loads the
// file takes its default overlap_tolerance from it (docs/case-file.md, [[particles]] file).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "granum/generate/granule.hpp"
#include "granum/io/particle_io.hpp"

namespace granum::io {

struct GranuleFile {
  real_t diameter = 0, porosity = 0, porosity_target = 0, coordination = 0, gap_tolerance = 0;
  std::uint64_t seed = 0;
  std::int64_t count = 0, bond_pairs = 0;
  real_t max_overlap = -1;                  // [-]; -1: not recorded (an older file)
  std::vector<ImportedParticle> primaries;  // in file order (by id)
};

// Written atomically (io/atomic_file.hpp); `material` names the primaries' material in the rows.
void write_granule(const std::filesystem::path& path, const generate::Granule& g, const std::string& material);

// Throws granum::InputError naming the file and line for a missing, truncated or foreign file.
GranuleFile read_granule(const std::filesystem::path& path);

}  // namespace granum::io
