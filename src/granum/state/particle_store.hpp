// ParticleStore: every per-grain quantity as its own contiguous array (structure of arrays).
//
// Slots [0, n_owned) are grains this process integrates; slots after them are reserved for ghost
// copies (periodic images, later MPI halos), which neighbour search sees but integration and
// output skip (ARCHITECTURE.md). Contacts, walls, outputs and checkpoints refer to the global id,
// never to a slot, so the arrays may be reordered for locality at any neighbour rebuild.
#pragma once
#include <cstddef>
#include <vector>

#include "granum/core/quat.hpp"
#include "granum/core/vec3.hpp"

namespace granum::state {

struct ParticleInit {
  ident_t id = -1;         // -1: the store assigns the next free id
  real_t radius = 0;       // [m]
  int material = 0;        // index into the MaterialTable
  Vec3 x{}, v{}, omega{};  // [m], [m/s], [rad/s]
};

// Everything the store holds of one grain: what migrates to another rank with it, and what a
// ghost copy carries (parallel/halo.hpp).
struct GrainRecord {
  ident_t id = -1;
  real_t radius = 0, mass = 0, inv_mass = 0, inv_inertia = 0;
  int material = 0;
  int contacts = 0;
  Vec3 x{}, v{}, omega{}, force{}, torque{};
  Quat q{};
};

class ParticleStore {
 public:
  // Per-grain arrays, all of length size().
  std::vector<ident_t> id;
  std::vector<real_t> radius, mass, inv_mass, inv_inertia;  // [m], [kg], [1/kg], [1/(kg m^2)]
  std::vector<int> material;
  std::vector<Vec3> x, v, omega;    // position [m], velocity [m/s], angular velocity [rad/s]
  std::vector<Vec3> force, torque;  // [N], [N m], of the last completed force evaluation
  std::vector<Quat> q;              // orientation
  std::vector<int> contacts;        // touching partners (particles and walls) at the last step

  std::size_t size() const { return id.size(); }
  std::size_t n_owned() const { return n_owned_; }

  // Appends an owned grain; density in [kg/m^3]. Returns its id.
  ident_t add(const ParticleInit& p, real_t density);

  // A grain as one record, and back: an owned grain (its id must be new to this store) or a ghost
  // copy, appended after the owned grains and every earlier ghost. Adding an owned grain drops the
  // ghosts first (they sit after the owned slots).
  GrainRecord record(std::size_t slot) const;
  void add_record(const GrainRecord& g);
  void add_records(const std::vector<GrainRecord>& gs);  // many at once: the id map is sorted once
  void add_ghost(const GrainRecord& g);
  void drop_ghosts();  // back to the owned grains only
  std::size_t n_ghosts() const { return size() - n_owned_; }

  // Removes the grains at the given slots (any order); ids are not reused.
  void remove(std::vector<index_t> slots);

  // Applies new_slot -> old slot: after the call, slot k holds what old slot order[k] held; every
  // slot in `order` is owned, and the ghosts are dropped.
  void permute(const std::vector<index_t>& order);

  // Slot of a global id, or -1.
  index_t slot_of(ident_t gid) const;

  // Slots of all owned grains in increasing id order; reductions that must not depend on the store
  // order (kinetic energy, statistics) walk this list.
  const std::vector<index_t>& by_id() const { return by_id_; }

  ident_t next_id() const { return next_id_; }
  void set_next_id(ident_t n) { next_id_ = n; }

 private:
  // f(array) for every per-grain array (what permute and drop_ghosts touch; add and record name
  // each one).
  template <class F>
  void each_array(F&& f) {
    f(id), f(radius), f(mass), f(inv_mass), f(inv_inertia), f(material), f(x), f(v), f(omega), f(force), f(torque),
        f(q), f(contacts);
  }
  void rebuild_maps();
  std::size_t n_owned_ = 0;
  ident_t next_id_ = 0;
  std::vector<index_t> by_id_;
};

}  // namespace granum::state
