// The step's thread team (core/team.hpp): every item in exactly one share, shares as documented,
// reductions equal to the serial ones, exceptions carried to the caller, and no lost wake-up when
// the workers sleep between loops (OMP_WAIT_POLICY=passive, and after a pause when spinning).
#include "granum/core/team.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

using granum::Team;

// Each item visited once, by the thread whose share holds it.
void expect_cover(Team& team, std::size_t n, const std::vector<std::size_t>* at) {
  std::vector<std::atomic<int>> seen(n);
  std::vector<int> owner(n, -1);
  auto body = [&](int t, std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      seen[k].fetch_add(1);
      owner[k] = t;
    }
  };
  if (at)
    team.for_shares(n, *at, 0, body);
  else
    team.for_shares(n, 0, body);
  for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(seen[k].load(), 1) << "item " << k << " of " << n;
  if (team.size() == 1 || n < 2) return;
  const bool used = at && at->size() == static_cast<std::size_t>(team.size()) + 1 && at->back() == n;
  for (int t = 0; t < team.size(); ++t) {
    const auto u = static_cast<std::size_t>(t);
    const std::size_t lo = used ? (*at)[u] : Team::share_begin(n, team.size(), t);
    const std::size_t hi = used ? (*at)[u + 1] : Team::share_begin(n, team.size(), t + 1);
    for (std::size_t k = lo; k < hi; ++k) ASSERT_EQ(owner[k], t) << "item " << k;
  }
}

TEST(Team, EveryItemOnceInItsShare) {
  for (int threads : {1, 2, 3, 4}) {
    Team team(threads);
    ASSERT_EQ(team.size(), threads);
    for (std::size_t n : {0, 1, 2, 3, 5, 17, 1000, 4099}) expect_cover(team, n, nullptr);
  }
}

TEST(Team, GivenSharesAreUsedAndBadOnesIgnored) {
  Team team(3);
  const std::vector<std::size_t> at{0, 10, 10, 40};  // an empty middle share
  expect_cover(team, 40, &at);
  // bounds for another n, or for another team size: the even split instead, still a cover
  expect_cover(team, 41, &at);
  const std::vector<std::size_t> two{0, 20, 40};
  expect_cover(team, 40, &two);
}

TEST(Team, FewItemsRunOnTheCaller) {
  Team team(2);
  const auto caller = std::this_thread::get_id();
  bool other = false;
  team.for_shares(100, 101, [&](int t, std::size_t lo, std::size_t hi) {
    EXPECT_EQ(t, 0);
    EXPECT_EQ(lo, 0u);
    EXPECT_EQ(hi, 100u);
    other |= std::this_thread::get_id() != caller;
  });
  EXPECT_FALSE(other);
}

TEST(Team, ReductionEqualsTheSerialOne) {
  std::vector<double> x(10007);
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = std::sin(0.37 * static_cast<double>(k)) * static_cast<double>(k % 97);
  double serial = -1e300;
  for (double v : x) serial = std::max(serial, v);
  for (int threads : {1, 2, 4}) {
    Team team(threads);
    struct MaxArg {
      double v;
      long k;
    };
    for (std::size_t n : {std::size_t{1}, std::size_t{2}, x.size()}) {
      const MaxArg m = team.reduce<MaxArg>(
          n, 0, MaxArg{-1e300, -1},
          [&](std::size_t lo, std::size_t hi) {
            MaxArg a{-1e300, -1};
            for (std::size_t k = lo; k < hi; ++k)
              if (x[k] > a.v) a = {x[k], static_cast<long>(k)};
            return a;
          },
          [](MaxArg a, MaxArg b) { return b.v > a.v ? b : a; });  // first index on ties, any split
      double want = -1e300;
      long at = -1;
      for (std::size_t k = 0; k < n; ++k)
        if (x[k] > want) {
          want = x[k];
          at = static_cast<long>(k);
        }
      EXPECT_EQ(m.v, want);
      EXPECT_EQ(m.k, at);
    }
    const double whole = team.reduce<double>(
        x.size(), 0, -1e300,
        [&](std::size_t lo, std::size_t hi) {
          double a = -1e300;
          for (std::size_t k = lo; k < hi; ++k) a = std::max(a, x[k]);
          return a;
        },
        [](double a, double b) { return std::max(a, b); });
    EXPECT_EQ(whole, serial);
  }
}

TEST(Team, AnExceptionInAShareReachesTheCaller) {
  Team team(2);
  EXPECT_THROW(team.for_shares(100, 0,
                               [&](int t, std::size_t, std::size_t) {
                                 if (t == 1) throw std::runtime_error("worker share");
                               }),
               std::runtime_error);
  EXPECT_THROW(team.for_shares(100, 0,
                               [&](int t, std::size_t, std::size_t) {
                                 if (t == 0) throw std::runtime_error("caller share");
                               }),
               std::runtime_error);
  expect_cover(team, 1000, nullptr);  // still usable
}

TEST(Team, NestedLoopRunsAlone) {
  Team team(2);
  std::atomic<int> inner_calls{0};
  team.for_shares(10, 0, [&](int, std::size_t, std::size_t) {
    team.for_shares(50, 0, [&](int t, std::size_t lo, std::size_t hi) {
      EXPECT_EQ(t, 0);
      EXPECT_EQ(hi - lo, 50u);
      inner_calls.fetch_add(1);
    });
  });
  EXPECT_EQ(inner_calls.load(), 2);  // once per outer share, each alone
}

// Many short loops, some after pauses long enough for a spinning worker to fall asleep: a lost
// wake-up would hang (the ctest timeout), a missed share would break the count.
void many_loops(Team& team) {
  std::vector<long> sum(team.size(), 0);
  long want = 0;
  for (int it = 0; it < 20000; ++it) {
    const std::size_t n = 2 + static_cast<std::size_t>(it % 64);
    team.for_shares(n, 0, [&](int t, std::size_t lo, std::size_t hi) {
      for (std::size_t k = lo; k < hi; ++k) sum[static_cast<std::size_t>(t)] += static_cast<long>(k);
    });
    want += static_cast<long>(n * (n - 1) / 2);
    if (it % 5000 == 4999) std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  long got = 0;
  for (long s : sum) got += s;
  EXPECT_EQ(got, want);
}

TEST(Team, NoLostWakeUpSpinning) {
  ::unsetenv("OMP_WAIT_POLICY");
  Team team(2);
  many_loops(team);
}

TEST(Team, NoLostWakeUpPassive) {
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  Team team(3);
  many_loops(team);
}

}  // namespace
