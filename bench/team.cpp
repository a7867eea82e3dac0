// What handing a loop to other threads costs on this machine: the step's Team (core/team.hpp)
// against OpenMP's `parallel for`, and the floor both sit on, one cache line passed between two
// cores. Usage: bench_team [threads]   (default 2; prints microseconds per loop)
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "granum/core/team.hpp"

namespace {

constexpr int kLoops = 100000;
constexpr std::size_t kItems = 1000;  // a loop's work: 1,000 multiply-adds, well under a microsecond

double micros_per_loop(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / kLoops;
}

void work(std::vector<double>& a, std::size_t lo, std::size_t hi) {
  for (std::size_t k = lo; k < hi; ++k) a[k] = a[k] * 1.0000001 + 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::stoi(argv[1]) : 2;
  omp_set_num_threads(threads);
  std::vector<double> a(kItems, 1.0);

  auto t0 = std::chrono::steady_clock::now();
  for (int it = 0; it < kLoops; ++it) work(a, 0, kItems);
  const double plain = micros_per_loop(t0);

  t0 = std::chrono::steady_clock::now();
  for (int it = 0; it < kLoops; ++it) {
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < kItems; ++k) a[k] = a[k] * 1.0000001 + 1e-9;
  }
  const double omp_region = micros_per_loop(t0);

  t0 = std::chrono::steady_clock::now();
#pragma omp parallel
  for (int it = 0; it < kLoops; ++it) {
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < kItems; ++k) a[k] = a[k] * 1.0000001 + 1e-9;
  }
  const double omp_barrier = micros_per_loop(t0);

  t0 = std::chrono::steady_clock::now();
  for (int it = 0; it < kLoops; ++it) {
#pragma omp parallel for schedule(static) if (it < 0)
    for (std::size_t k = 0; k < kItems; ++k) a[k] = a[k] * 1.0000001 + 1e-9;
  }
  const double omp_serial = micros_per_loop(t0);

  double team_loop = 0;
  {
    granum::Team team(threads);
    t0 = std::chrono::steady_clock::now();
    for (int it = 0; it < kLoops; ++it)
      team.for_shares(kItems, 0, [&](int, std::size_t lo, std::size_t hi) { work(a, lo, hi); });
    team_loop = micros_per_loop(t0);
  }

  // One cache line handed back and forth between two threads: the one-way time.
  alignas(64) std::atomic<long> line{0};
  constexpr long kHandovers = 1000000;
  t0 = std::chrono::steady_clock::now();
  std::thread other([&] {
    for (long i = 1; i < kHandovers; i += 2) {
      while (line.load(std::memory_order_acquire) != i) {
      }
      line.store(i + 1, std::memory_order_release);
    }
  });
  for (long i = 0; i < kHandovers; i += 2) {
    while (line.load(std::memory_order_acquire) != i) {
    }
    line.store(i + 1, std::memory_order_release);
  }
  other.join();
  const double handover_ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / kHandovers;

  double sum = 0;
  for (double v : a) sum += v;
  std::printf(
      "threads %d, %zu items a loop (us per loop): plain %.3f | OpenMP parallel for %.3f, omp for in one region "
      "%.3f, serialised region (if false) %.3f | granum Team %.3f | cache line one way %.0f ns  (%g)\n",
      threads, kItems, plain, omp_region, omp_barrier, omp_serial, team_loop, handover_ns, sum);
  return 0;
}
