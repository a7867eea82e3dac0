#include "granum/state/particle_store.hpp"

#include <algorithm>
#include <stdexcept>

namespace granum::state {

ident_t ParticleStore::add(const ParticleInit& p, real_t density) {
  const ident_t gid = p.id >= 0 ? p.id : next_id_;
  if (gid > max_ident)
    throw std::invalid_argument("particle id " + std::to_string(gid) +
                                " exceeds the largest id, 2^53 - 1 = " + std::to_string(max_ident));
  if (slot_of(gid) >= 0) throw std::invalid_argument("particle id " + std::to_string(gid) + " is used twice");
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

template <class T>
static void apply_order(std::vector<T>& a, const std::vector<index_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[static_cast<std::size_t>(order[k])];
  a.swap(out);
}

void ParticleStore::permute(const std::vector<index_t>& order) {
  apply_order(id, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inv_mass, order);
  apply_order(inv_inertia, order);
  apply_order(material, order);
  apply_order(x, order);
  apply_order(v, order);
  apply_order(omega, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(q, order);
  apply_order(contacts, order);
  n_owned_ = id.size();
  rebuild_maps();
}

void ParticleStore::remove(std::vector<index_t> slots) {
  std::vector<char> drop(size(), 0);
  for (index_t s : slots) drop[static_cast<std::size_t>(s)] = 1;
  std::vector<index_t> keep;
  keep.reserve(size());
  for (std::size_t k = 0; k < size(); ++k)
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
  by_id_.resize(id.size());
  for (std::size_t k = 0; k < id.size(); ++k) by_id_[k] = static_cast<index_t>(k);
  std::sort(by_id_.begin(), by_id_.end(), [this](index_t a, index_t b) { return id[a] < id[b]; });
}

}  // namespace granum::state
