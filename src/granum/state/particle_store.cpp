#include "granum/state/particle_store.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace granum::state {

ident_t ParticleStore::add(const ParticleInit& p, real_t density) {
  const ident_t gid = p.id >= 0 ? p.id : next_id_;
  if (gid > max_ident)
    throw std::invalid_argument("particle id " + std::to_string(gid) +
                                " exceeds the largest id, 2^53 - 1 = " + std::to_string(max_ident));
  if (slot_of(gid) >= 0) throw std::invalid_argument("particle id " + std::to_string(gid) + " is used twice");
  drop_ghosts();  // an owned grain goes before them
  const real_t r = p.radius;
  const real_t m = density * (4.0 / 3.0) * pi * r * r * r;
  id.push_back(gid);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));  // solid sphere, I = (2/5) m R^2
  material.push_back(p.material);
  x.push_back(p.x);
  v.push_back(p.v);
  omega.push_back(p.omega);
  force.emplace_back();
  torque.emplace_back();
  q.emplace_back();
  contacts.push_back(0);
  ++n_owned_;
  next_id_ = std::max(next_id_, gid + 1);
  // keep by_id_ sorted: appended ids are normally the largest
  if (by_id_.empty() || id[by_id_.back()] < gid) {
    by_id_.push_back(static_cast<index_t>(id.size() - 1));
  } else {
    rebuild_maps();
  }
  return gid;
}

// f(array, field) for every per-grain array and its field of the record: record() and add_ghost()
// walk the same list, so a new array cannot be forgotten by one of them.
template <class Store, class Record, class F>
static void each_field(Store& s, Record& g, F&& f) {
  f(s.id, g.id), f(s.radius, g.radius), f(s.mass, g.mass), f(s.inv_mass, g.inv_mass), f(s.inv_inertia, g.inv_inertia),
      f(s.material, g.material), f(s.contacts, g.contacts), f(s.x, g.x), f(s.v, g.v), f(s.omega, g.omega),
      f(s.force, g.force), f(s.torque, g.torque), f(s.q, g.q);
}

GrainRecord ParticleStore::record(std::size_t k) const {
  GrainRecord g;
  each_field(*this, g, [k](const auto& array, auto& field) { field = array[k]; });
  return g;
}

void ParticleStore::add_ghost(const GrainRecord& g) {
  each_field(*this, g, [](auto& array, const auto& field) { array.push_back(field); });
}

void ParticleStore::add_record(const GrainRecord& g) { add_records({g}); }

void ParticleStore::add_records(const std::vector<GrainRecord>& gs) {
  // checked before anything is added: a refused batch leaves the store as it was
  std::vector<ident_t> ids;
  ids.reserve(gs.size());
  for (const GrainRecord& g : gs) {
    if (g.id < 0 || g.id > max_ident)
      throw std::invalid_argument("particle id " + std::to_string(g.id) + " out of range");
    if (slot_of(g.id) >= 0) throw std::invalid_argument("particle id " + std::to_string(g.id) + " is used twice");
    ids.push_back(g.id);
  }
  std::sort(ids.begin(), ids.end());
  const auto twice = std::adjacent_find(ids.begin(), ids.end());
  if (twice != ids.end()) throw std::invalid_argument("particle id " + std::to_string(*twice) + " is used twice");
  drop_ghosts();
  for (const GrainRecord& g : gs) {
    add_ghost(g);
    next_id_ = std::max(next_id_, g.id + 1);
  }
  n_owned_ = id.size();
  rebuild_maps();
}

void ParticleStore::drop_ghosts() {
  each_array([n = n_owned_](auto& a) { a.resize(n); });
}

template <class T>
static void apply_order(std::vector<T>& a, const std::vector<index_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[static_cast<std::size_t>(order[k])];
  a.swap(out);
}

void ParticleStore::permute(const std::vector<index_t>& order) {
  for (index_t k : order)
    if (k < 0 || static_cast<std::size_t>(k) >= n_owned_)
      throw std::logic_error("ParticleStore::permute: not an owned slot");
  each_array([&order](auto& a) { apply_order(a, order); });
  n_owned_ = id.size();
  rebuild_maps();
}

void ParticleStore::remove(std::vector<index_t> slots) {
  std::vector<char> drop(n_owned_, 0);
  for (index_t s : slots) {
    if (s < 0 || static_cast<std::size_t>(s) >= n_owned_)
      throw std::logic_error("ParticleStore::remove: not an owned slot");
    drop[static_cast<std::size_t>(s)] = 1;
  }
  std::vector<index_t> keep;
  keep.reserve(n_owned_);
  for (std::size_t k = 0; k < n_owned_; ++k)
    if (!drop[k]) keep.push_back(static_cast<index_t>(k));
  permute(keep);
}

// A binary search of by_id_, which add() and rebuild_maps() keep sorted: no hash map of 40 bytes a
// grain beside the store. O(log N); slot_of serves setup, checkpoints and bonds, not the step.
index_t ParticleStore::slot_of(ident_t gid) const {
  auto it = std::lower_bound(by_id_.begin(), by_id_.end(), gid,
                             [this](index_t s, ident_t g) { return id[static_cast<std::size_t>(s)] < g; });
  return it != by_id_.end() && id[static_cast<std::size_t>(*it)] == gid ? *it : -1;
}

void ParticleStore::rebuild_maps() {
  by_id_.resize(n_owned_);
  for (std::size_t k = 0; k < n_owned_; ++k) by_id_[k] = static_cast<index_t>(k);
  std::sort(by_id_.begin(), by_id_.end(), [this](index_t a, index_t b) { return id[a] < id[b]; });
}

}  // namespace granum::state
