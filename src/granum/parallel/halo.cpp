#include "granum/parallel/halo.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace granum::parallel {

std::size_t migrate(state::ParticleStore& p, const Slabs& s, Comm& comm) {
  p.drop_ghosts();
  const int me = comm.rank(), ranks = comm.size();
  if (s.ranks() != ranks) throw std::logic_error("migrate: slabs for another rank count");
  if (ranks == 1) return 0;
  std::vector<Bytes> out(static_cast<std::size_t>(ranks));
  std::vector<index_t> stay;
  stay.reserve(p.n_owned());
  std::size_t left = 0;
  for (std::size_t k = 0; k < p.n_owned(); ++k) {
    const int r = s.owner(p.x[k][s.axis]);
    if (r == me) {
      stay.push_back(static_cast<index_t>(k));
    } else {
      Writer(out[static_cast<std::size_t>(r)]).put(p.record(k));
      ++left;
    }
  }
  if (left > 0) p.permute(stay);
  const std::vector<Bytes> in = comm.exchange(std::move(out));
  std::vector<state::GrainRecord> arrived;
  for (const Bytes& m : in) {
    Reader rd(m);
    while (!rd.done()) arrived.push_back(rd.get<state::GrainRecord>());
  }
  p.add_records(arrived);
  return left;
}

Halo build_halo(state::ParticleStore& p, const Slabs& s, double width, Comm& comm) {
  p.drop_ghosts();
  const int me = comm.rank(), ranks = comm.size();
  if (s.ranks() != ranks) throw std::logic_error("build_halo: slabs for another rank count");
  Halo h;
  h.width = width;
  h.send.resize(static_cast<std::size_t>(ranks));
  h.from.assign(static_cast<std::size_t>(ranks) + 1, 0);
  if (ranks == 1) return h;
  std::vector<Bytes> out(static_cast<std::size_t>(ranks));
  const double lo = s.cut.front(), hi = s.cut.back();
  std::vector<int> to;  // the ranks that need one grain
  for (std::size_t k = 0; k < p.n_owned(); ++k) {
    const double c = p.x[k][s.axis];
    to.clear();
    for (int img = s.periodic ? -1 : 0; img <= (s.periodic ? 1 : 0); ++img) {
      const double ci = c + img * s.period;
      if (s.periodic && (ci + width < lo || ci - width >= hi)) continue;
      // the ranks whose slab widened by `width` holds the image: owner(ci - w) to owner(ci + w)
      const int r0 = s.owner(std::max(ci - width, lo)), r1 = s.owner(ci + width);
      for (int r = r0; r <= r1; ++r)
        if (r != me && std::find(to.begin(), to.end(), r) == to.end()) to.push_back(r);
    }
    for (const int r : to) {
      Writer(out[static_cast<std::size_t>(r)]).put(p.record(k));
      h.send[static_cast<std::size_t>(r)].push_back(static_cast<index_t>(k));
    }
  }
  const std::vector<Bytes> in = comm.exchange(std::move(out));
  for (int r = 0; r < ranks; ++r) {
    Reader rd(in[static_cast<std::size_t>(r)]);
    while (!rd.done()) p.add_ghost(rd.get<state::GrainRecord>());
    h.from[static_cast<std::size_t>(r) + 1] = p.n_ghosts();
  }
  return h;
}

void refresh_ghosts(state::ParticleStore& p, const Halo& h, Comm& comm) {
  const int ranks = comm.size();
  if (ranks == 1) return;
  struct Motion {
    Vec3 x, v, omega;
    Quat q;
  };
  std::vector<Bytes> out(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    Writer w(out[static_cast<std::size_t>(r)]);
    for (const index_t k : h.send[static_cast<std::size_t>(r)]) {
      const auto s = static_cast<std::size_t>(k);
      w.put(Motion{p.x[s], p.v[s], p.omega[s], p.q[s]});
    }
  }
  const std::vector<Bytes> in = comm.exchange(std::move(out));
  for (int r = 0; r < ranks; ++r) {
    Reader rd(in[static_cast<std::size_t>(r)]);
    for (std::size_t g = h.from[static_cast<std::size_t>(r)]; g < h.from[static_cast<std::size_t>(r) + 1]; ++g) {
      const auto m = rd.get<Motion>();
      const std::size_t s = p.n_owned() + g;
      p.x[s] = m.x;
      p.v[s] = m.v;
      p.omega[s] = m.omega;
      p.q[s] = m.q;
    }
    if (!rd.done()) throw std::logic_error("refresh_ghosts: a rank sent more ghosts than the halo holds");
  }
}

}  // namespace granum::parallel
