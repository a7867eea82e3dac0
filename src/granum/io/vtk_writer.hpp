// ParaView output: one .vtu of the grains per frame, the walls as surfaces (.vtp), optionally the
// contact network as lines (.vtp), and .pvd indexes with the frame times. Every file is written
// atomically. Point data of the grains: id, radius [m], material, velocity [m/s],
// angular_velocity [rad/s], force [N], torque [N m], contacts [-], orientation (quaternion w x y z).
// Walls' cell data: wall (index), force [N], velocity [m/s], displacement [m]. Contacts' cell data:
// normal_force [N], tangential_force [N], overlap [m], id_i, id_j. Field data of every file:
// TimeValue [s], step. docs/output.md describes them all.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "granum/sim/simulation.hpp"

namespace granum::io {

struct VtkOptions {
  bool contacts = false;  // also write the contact network
  bool binary = false;    // appended raw binary instead of ASCII
};

class VtkSeries {
 public:
  // Files go to dir/particles_NNNNNN.vtu, dir/walls_NNNNNN.vtp, dir/contacts_NNNNNN.vtp and
  // dir/particles.pvd, dir/walls.pvd, dir/contacts.pvd.
  VtkSeries(std::filesystem::path dir, VtkOptions opt);
  void write_frame(const sim::Simulation& sim);
  int frames() const { return static_cast<int>(times_.size()); }
  // For restart: the frames already written (the .pvd is rebuilt with them).
  void set_history(std::vector<double> times) { times_ = std::move(times); }
  const std::vector<double>& times() const { return times_; }

 private:
  std::filesystem::path dir_;
  VtkOptions opt_;
  std::vector<double> times_;
  int bond_first_ = -1;  // the first frame with bond files; -1: none yet
};

}  // namespace granum::io
