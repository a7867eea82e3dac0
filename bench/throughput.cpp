// Whole-step throughput: particle-timesteps per second and peak memory on the peers' lattice case.
// Usage: bench_throughput 500|10k|100k [threads]   (1,000 warm-up steps, then 4,000 timed steps)
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "lattice_case.hpp"

static long rss_kb(const char* field) {  // from /proc/self/status: VmRSS or VmHWM
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(std::strlen(field) + 1));
  return 0;
}

int main(int argc, char** argv) {
  const std::string size = argc > 1 ? argv[1] : "10k";
  const int threads = argc > 2 ? std::stoi(argv[2]) : 1;
  omp_set_num_threads(threads);
  int nx = 25, ny = 25, nz = 16;
  if (size == "100k") {
    nx = 50;
    ny = 50;
    nz = 40;
  } else if (size == "500") {  // the demo's size: what a second thread gains on a small case
    nx = 10;
    ny = 10;
    nz = 5;
  }
  const long base_kb = rss_kb("VmRSS:");
  granum::sim::Simulation s = granum::bench::lattice_case(nx, ny, nz);
  const auto n = static_cast<double>(s.particles().size());
  s.run(1000);
  const granum::sim::PhaseTimes before = s.phase_times();
  const auto t0 = std::chrono::steady_clock::now();
  s.run(size == "500" ? 40000 : 4000);
  const granum::sim::PhaseTimes ph = s.phase_times();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long peak_kb = rss_kb("VmHWM:"), end_kb = rss_kb("VmRSS:");
  const auto rebuilds = static_cast<long long>(s.diagnostics().rebuilds);
  // A rebuild that carries the touching rows' history (the first one had none): a long run's peak.
  s.invalidate_neighbors();
  s.run(10);
  const long rebuild_kb = rss_kb("VmHWM:");
  std::printf(
      "case %s  N %.0f  threads %d  timed steps 4000  loop %.3f s  particle-steps/s %.3e  "
      "contacts/particle %.2f  rebuilds %lld  peak RSS %.1f MB  (%.0f B/particle above start; %.0f B at the end; "
      "%.0f B after a rebuild with history)\n",
      size.c_str(), n, threads, secs, n * (size == "500" ? 40000 : 4000) / secs,
      2.0 * static_cast<double>(s.contact_count()) / n, rebuilds, peak_kb / 1024.0, (peak_kb - base_kb) * 1024.0 / n,
      (end_kb - base_kb) * 1024.0 / n, (rebuild_kb - base_kb) * 1024.0 / n);
  // Where the timed steps went, in nanoseconds per particle-step (sim/phase_times.hpp).
  const double per = 1e9 / (n * (size == "500" ? 40000 : 4000));
  std::printf(
      "  ns per particle-step: contacts %.1f  walls %.1f  gather %.1f  integration %.1f  neighbour %.1f  "
      "bonds %.1f  untimed %.1f\n",
      (ph.contacts - before.contacts) * per, (ph.walls - before.walls) * per, (ph.gather - before.gather) * per,
      (ph.integration - before.integration) * per, (ph.neighbor - before.neighbor) * per,
      (ph.bonds - before.bonds) * per, (secs - (ph.total() - before.total())) * per);
  return 0;
}
