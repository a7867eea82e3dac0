#include "granum/parallel/reduce.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace granum::parallel {

Vec3 sum_by_id(const std::vector<ident_t>& ids, const std::vector<Vec3>& values, Comm& comm) {
  if (ids.size() != values.size()) throw std::logic_error("sum_by_id: one value per id expected");
  struct Row {
    ident_t id;
    Vec3 v;
  };
  Bytes mine;
  Writer w(mine);
  for (std::size_t k = 0; k < ids.size(); ++k) w.put(Row{ids[k], values[k]});
  std::vector<Row> all;
  for (const Bytes& m : comm.allgather(mine)) {
    Reader rd(m);
    while (!rd.done()) all.push_back(rd.get<Row>());
  }
  std::sort(all.begin(), all.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < all.size(); ++k)
    if (all[k].id == all[k - 1].id)
      throw std::logic_error("sum_by_id: id " + std::to_string(all[k].id) + " on two ranks");
  Vec3 s{};
  for (const Row& r : all) s += r.v;
  return s;
}

}  // namespace granum::parallel
