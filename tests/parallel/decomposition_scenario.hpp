// A decomposition scenario run by every rank of a Comm: grains move by a smooth flow plus a
// jitter (a pure function of id and step, so every rank can compute where every grain is), the
// slabs are rebalanced every third step, grains migrate, the halo is rebuilt, and each step is
// checked against a brute-force reference over all grains:
//  - every grain is owned by exactly one rank, the one whose slab holds it, with its data bitwise
//    as the reference trajectory has it;
//  - each rank's pairs (owned with owned or ghost, within R_i + R_j + skin, by N^2 search, and by
//    the cell list over owned and ghost grains) are exactly the reference pairs with an owned grain
//    there: none lost, none doubled;
//  - each bond with an owned grain finds its partner on that rank (owned or ghost);
//  - ghost refreshes carry the owners' new velocities;
//  - after a rebalance the costs are shared out evenly.
// Used by unit_parallel (in-process ranks) and mpi_parallel (MPI ranks), with run_sum_by_id below.
#pragma once
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "granum/core/rng.hpp"
#include "granum/neighbor/neighbor_list.hpp"
#include "granum/parallel/halo.hpp"
#include "granum/parallel/reduce.hpp"

namespace granum::test {

struct DecompositionCase {
  const char* name = "";
  Vec3 box{30e-3, 12e-3, 12e-3};  // [m], from the origin
  bool periodic[3] = {false, false, false};
  int grains = 600;
  int steps = 18;
  double r_min = 0.5e-3, r_max = 1e-3, skin = 0.2e-3;  // [m]
  bool far_ghosts = false;                             // on 4 ranks, some ghosts must come from two ranks away
  bool two_images = false;  // on 2 ranks, some ghosts must be within reach through two of their images
};

// The cases both tests run: a wall-bounded box, periodic along the cut axis, periodic in x, y and
// z, slabs thinner than the halo (7 mm on 4 ranks: slabs of about 1.75 mm under a 2.2 mm halo), and
// a period shorter than a slab and two halos (7 x 5 x 5 mm, periodic everywhere: on 2 ranks a
// slab of 3.5 mm sees a grain of the other through both of its images, on 3 and 4 ranks a rank's
// own grains come within reach across the seam; the axes not cut are as short, 5 mm against a
// 4.4 mm interaction range twice over).
inline std::vector<DecompositionCase> decomposition_cases() {
  std::vector<DecompositionCase> cases(5);
  cases[0].name = "wall-bounded box";
  cases[1].name = "periodic x";
  cases[1].periodic[0] = true;
  cases[2].name = "periodic x, y, z";
  cases[2].box = {24e-3, 12e-3, 12e-3};
  cases[2].periodic[0] = cases[2].periodic[1] = cases[2].periodic[2] = true;
  cases[3].name = "thin slabs";
  cases[3].box = {7e-3, 6e-3, 6e-3};
  cases[3].grains = 300;
  cases[3].far_ghosts = true;
  cases[4].name = "short period";
  cases[4].box = {7e-3, 5e-3, 5e-3};
  cases[4].periodic[0] = cases[4].periodic[1] = cases[4].periodic[2] = true;
  cases[4].grains = 150;
  cases[4].far_ghosts = true;
  cases[4].two_images = true;
  return cases;
}

// The failures seen on this rank (empty: all checks passed).
inline std::vector<std::string> run_decomposition(parallel::Comm& comm, const DecompositionCase& c) {
  std::vector<std::string> fail;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok && fail.size() < 20)
      fail.push_back(std::string(c.name) + ", rank " + std::to_string(comm.rank()) + ": " + what);
    return ok;
  };
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = c.box;
  for (int a = 0; a < 3; ++a) d.periodic[a] = c.periodic[a];
  const double width = 2 * c.r_max + c.skin;
  const auto n = static_cast<std::size_t>(c.grains);

  // The reference: every grain, on every rank.
  std::vector<Vec3> x(n);
  std::vector<double> r(n);
  for (std::size_t k = 0; k < n; ++k) {
    r[k] = c.r_min + (c.r_max - c.r_min) * uniform01(7, 1, k);
    for (int a = 0; a < 3; ++a) x[k][a] = c.box[a] * uniform01(7, 2 + a, k);
  }
  // Bonds: the pairs that overlap at the start.
  std::vector<std::pair<ident_t, ident_t>> bonds;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (norm(d.separation(x[a], x[b])) < r[a] + r[b]) bonds.emplace_back(a, b);
  auto move = [&](Vec3& p, std::size_t id, int step) {
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      // a rigid sway (migration across every cut), a gentle shear flow, a jitter
      p[a] += 0.3 * width * std::sin(0.9 * step + a) + 0.002 * c.box[b] * std::sin(2 * pi * p[b] / c.box[b] + step) +
              0.02 * c.r_min * (2 * uniform01(9, static_cast<std::uint64_t>(step), 3 * id + a) - 1);
    }
    d.wrap(p);
  };

  state::ParticleStore p;
  if (comm.rank() == 0)
    for (std::size_t k = 0; k < n; ++k) {
      state::ParticleInit g;
      g.id = static_cast<ident_t>(k);
      g.radius = r[k];
      g.x = x[k];
      p.add(g, 2650);
    }
  parallel::Slabs slabs;
  slabs.cut.assign(static_cast<std::size_t>(comm.size()) + 1, 0.0);
  slabs.cut.front() = -1e300;
  slabs.cut.back() = 1e300;  // everything on the last rank until the first balance
  // that the scenario exercises what it checks
  std::int64_t moved = 0, ghosts = 0, seam = 0, far = 0, twice = 0, images = 0;
  for (int step = 0; step < c.steps; ++step) {
    for (std::size_t k = 0; k < n; ++k) move(x[k], k, step);
    for (std::size_t k = 0; k < p.n_owned(); ++k) move(p.x[k], static_cast<std::size_t>(p.id[k]), step);
    std::vector<std::int64_t> cost(p.n_owned());
    for (std::size_t k = 0; k < p.n_owned(); ++k) cost[k] = 1 + p.id[k] % 5;
    const bool rebalance = step % 3 == 0;
    if (rebalance) slabs = parallel::balance_slabs(p.n_owned(), p.x.data(), cost.data(), d, comm);
    moved += static_cast<std::int64_t>(parallel::migrate(p, slabs, comm));
    const parallel::Halo halo = parallel::build_halo(p, slabs, width, comm);
    const std::string at = "step " + std::to_string(step) + ": ";

    // Ownership and data.
    std::set<ident_t> owned;
    std::int64_t my_cost = 0;
    for (std::size_t k = 0; k < p.n_owned(); ++k) {
      const auto id = static_cast<std::size_t>(p.id[k]);
      owned.insert(p.id[k]);
      my_cost += 1 + p.id[k] % 5;
      check(slabs.owner(p.x[k][slabs.axis]) == comm.rank(), at + "grain " + std::to_string(id) + " outside its slab");
      check(p.x[k].x == x[id].x && p.x[k].y == x[id].y && p.x[k].z == x[id].z && p.radius[k] == r[id],
            at + "grain " + std::to_string(id) + " lost its bits");
    }
    parallel::Bytes mine;
    parallel::Writer w(mine);
    for (ident_t id : owned) w.put(id);
    std::vector<int> times(n, 0);
    for (const parallel::Bytes& m : comm.allgather(mine)) {
      parallel::Reader rd(m);
      while (!rd.done()) ++times[static_cast<std::size_t>(rd.get<ident_t>())];
    }
    for (std::size_t k = 0; k < n; ++k)
      check(times[k] == 1, at + "grain " + std::to_string(k) + " owned " + std::to_string(times[k]) + " times");
    if (rebalance) {
      const double imb = parallel::imbalance(my_cost, comm);
      check(imb >= 1.0 && imb < 1.1, at + "imbalance " + std::to_string(imb) + " after a rebalance");
    }

    // Ghosts: copies of other ranks' grains, each once, bitwise where the reference has them.
    std::set<ident_t> present = owned;
    for (std::size_t g = p.n_owned(); g < p.size(); ++g) {
      const auto id = static_cast<std::size_t>(p.id[g]);
      check(present.insert(p.id[g]).second, at + "ghost " + std::to_string(id) + " twice or also owned");
      check(p.x[g].x == x[id].x && p.x[g].y == x[id].y && p.x[g].z == x[id].z && p.radius[g] == r[id],
            at + "ghost " + std::to_string(id) + " differs from its owner");
    }
    ghosts += static_cast<std::int64_t>(p.n_ghosts());
    {
      // ghosts within reach through an image across the seam, and through two images
      const auto me = static_cast<std::size_t>(comm.rank());
      const double lo = slabs.cut[me], hi = slabs.cut[me + 1];
      auto near = [&](double cc) { return cc >= lo - width && cc < hi + width; };
      for (std::size_t g = p.n_owned(); g < p.size() && slabs.periodic; ++g) {
        const double cg = p.x[g][slabs.axis];
        const int through = near(cg) + near(cg - slabs.period) + near(cg + slabs.period);
        seam += !near(cg);
        twice += through >= 2;
      }
    }
    for (int r = 0; r < comm.size(); ++r)
      if (r < comm.rank() - 1 || r > comm.rank() + 1)
        far += static_cast<std::int64_t>(halo.from[static_cast<std::size_t>(r) + 1] -
                                         halo.from[static_cast<std::size_t>(r)]);

    // Pairs: the rank's N^2 search against the reference's.
    std::vector<std::pair<ident_t, ident_t>> local;
    for (std::size_t i = 0; i < p.n_owned(); ++i)
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (j < p.n_owned() && p.id[j] <= p.id[i]) continue;
        if (j == i) continue;
        const double cut = p.radius[i] + p.radius[j] + c.skin;
        if (norm2(d.separation(p.x[i], p.x[j])) < cut * cut)
          local.emplace_back(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
      }
    std::sort(local.begin(), local.end());
    check(std::adjacent_find(local.begin(), local.end()) == local.end(), at + "a pair found twice");
    std::vector<std::pair<ident_t, ident_t>> ref;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        if (!owned.count(static_cast<ident_t>(a)) && !owned.count(static_cast<ident_t>(b))) continue;
        const double cut = r[a] + r[b] + c.skin;
        if (norm2(d.separation(x[a], x[b])) < cut * cut) ref.emplace_back(a, b);
      }
    if (!check(local == ref,
               at + std::to_string(local.size()) + " pairs found, the reference has " + std::to_string(ref.size()))) {
      std::vector<std::pair<ident_t, ident_t>> lost;
      std::set_difference(ref.begin(), ref.end(), local.begin(), local.end(), std::back_inserter(lost));
      for (std::size_t k = 0; k < lost.size() && k < 3; ++k)
        check(false, at + "lost pair " + std::to_string(lost[k].first) + "-" + std::to_string(lost[k].second));
    }

    // The cell list over owned and ghost grains finds the same pairs, each under its lower id.
    {
      const auto me = static_cast<std::size_t>(comm.rank());
      const neighbor::RankSlab slab{slabs.axis, slabs.cut[me], slabs.cut[me + 1]};
      neighbor::CellList cells;
      neighbor::PairList list;
      cells.build(p, d, c.skin, list, &slab);
      images += static_cast<std::int64_t>(cells.images());
      std::vector<std::pair<ident_t, ident_t>> found;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const auto i = static_cast<std::size_t>(list.i[k]), j = static_cast<std::size_t>(list.j[k]);
        check(p.id[i] < p.id[j], at + "a cell-list pair not under its lower id");
        check(i < p.n_owned() || j < p.n_owned(), at + "a cell-list pair of two ghosts");
        check(k == 0 || list.i[k] >= list.i[k - 1], at + "cell-list pairs not grouped by their first slot");
        found.emplace_back(p.id[i], p.id[j]);
      }
      std::sort(found.begin(), found.end());
      check(found == ref, at + "the cell list found " + std::to_string(found.size()) + " pairs, the reference has " +
                              std::to_string(ref.size()));
    }

    // Bonds with an owned end see their partner.
    for (const auto& [a, b] : bonds) {
      if (!owned.count(a) && !owned.count(b)) continue;
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      if (!check(norm(d.separation(x[ua], x[ub])) < width, at + "the scenario stretched a bond past the halo"))
        continue;
      check(present.count(a) && present.count(b),
            at + "bond " + std::to_string(a) + "-" + std::to_string(b) + " misses its partner");
    }

    // A refresh carries the owners' velocities to the ghosts.
    for (std::size_t k = 0; k < p.n_owned(); ++k) p.v[k] = {static_cast<double>(p.id[k]), static_cast<double>(step), 1};
    parallel::refresh_ghosts(p, halo, comm);
    for (std::size_t g = p.n_owned(); g < p.size(); ++g)
      check(p.v[g].x == static_cast<double>(p.id[g]) && p.v[g].y == step, at + "a ghost missed its refresh");
  }
  moved = comm.sum(moved);
  ghosts = comm.sum(ghosts);
  seam = comm.sum(seam);
  far = comm.sum(far);
  twice = comm.sum(twice);
  images = comm.sum(images);
  check(!(d.any_periodic()) || images > 0, "no periodic image was binned by the neighbour search");
  check(!c.two_images || comm.size() != 2 || twice > 0, "no ghost was within reach through two images");
  if (comm.size() > 1) {
    check(moved > 0 && ghosts > 0, "no grain migrated or no ghost was made: the scenario tests nothing");
    check(!slabs.periodic || seam > 0, "no ghost crossed the periodic seam");
    check(!c.far_ghosts || comm.size() < 4 || far > 0, "no ghost came from two ranks away");
  }
  return fail;
}

// sum_by_id on this Comm against the serial loop over the same rows in id order: values over 32
// orders of magnitude (the order of the additions shows in the bits), split among the ranks by a
// hash, not by id ranges, and each rank's rows in reverse. The failures on this rank.
inline std::vector<std::string> run_sum_by_id(parallel::Comm& comm) {
  std::vector<std::string> fail;
  const std::size_t n = 500;
  std::vector<ident_t> ids(n);
  std::vector<Vec3> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = static_cast<ident_t>(3 * k + 1);
    for (int a = 0; a < 3; ++a)
      v[k][a] = (uniform01(5, static_cast<std::uint64_t>(a), k) - 0.5) *
                std::pow(10.0, 32 * uniform01(6, static_cast<std::uint64_t>(a), k) - 16);
  }
  Vec3 serial{}, reversed{};
  for (std::size_t k = 0; k < n; ++k) serial += v[k];
  for (std::size_t k = n; k-- > 0;) reversed += v[k];
  if (serial.x == reversed.x && serial.y == reversed.y && serial.z == reversed.z)
    fail.push_back("sum_by_id: the data does not tell one order from another");
  std::vector<ident_t> my_ids;
  std::vector<Vec3> my_v;
  for (std::size_t k = n; k-- > 0;)
    if (static_cast<int>(mix64(k) % static_cast<std::uint64_t>(comm.size())) == comm.rank()) {
      my_ids.push_back(ids[k]);
      my_v.push_back(v[k]);
    }
  const Vec3 s = parallel::sum_by_id(my_ids, my_v, comm);
  if (!(s.x == serial.x && s.y == serial.y && s.z == serial.z))
    fail.push_back("sum_by_id, rank " + std::to_string(comm.rank()) + ": not the bits of the serial sum in id order");
  return fail;
}

}  // namespace granum::test
