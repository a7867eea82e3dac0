// The cases of verify_decomposed_simulation (tests/parallel/simulation_cases.hpp) over MPI ranks
// (MpiComm), one process a rank, under mpiexec on 1 to 4 ranks (label mpi). Every rank also runs
// the serial case by itself and compares the gathered grains, the walls and the statistics with
// it, bit for bit. The exit code is 1 when anything differs.
#include <mpi.h>

#include <cstdio>

#include "granum/parallel/mpi_comm.hpp"
#include "parallel/simulation_cases.hpp"

using namespace granum;

namespace {

// The grains of every rank gathered by id, with the migration and ghost counts; the walls and the
// statistics (over all ranks already) as this rank has them.
test::Outcome gather(const sim::Simulation& s, parallel::Comm& comm, std::size_t& records) {
  test::Outcome mine;
  test::collect(s, mine);
  parallel::Bytes b;
  parallel::Writer w(b);
  w.put(mine.migrated);
  w.put(mine.ghosts);
  for (const auto& [id, g] : mine.grains) w.put(g);
  test::Outcome all;
  all.walls = s.walls();
  records = 0;
  for (const parallel::Bytes& m : comm.allgather(b)) {
    parallel::Reader rd(m);
    all.migrated += rd.get<std::int64_t>();
    all.ghosts += rd.get<std::int64_t>();
    while (!rd.done()) {
      const auto g = rd.get<state::GrainRecord>();
      all.grains.emplace(g.id, g);
      ++records;
    }
  }
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int failed = 0;
  {
    parallel::MpiComm comm;
    omp_set_num_threads(1);
    for (const test::SimulationCase& c : test::simulation_cases()) {
      try {
        const test::Outcome ref = test::serial(c.build, c.steps, c.act);
        auto s = c.build();
        s->set_comm(&comm);
        const std::vector<test::Stats> series = test::run_sampled(*s, c.steps, c.act);
        const test::Stats end = test::stats_of(*s);
        std::size_t records = 0;
        test::Outcome got = gather(*s, comm, records);
        got.series = series;
        got.stats = end;
        {
          std::vector<std::string> fails = test::differences(ref, got);
          if (records != got.grains.size()) fails.push_back("a grain is owned by two ranks");
          if (c.crosses_cuts && comm.size() > 1 && got.migrated == 0) fails.push_back("no grain crossed a cut");
          if (comm.size() > 1 && got.ghosts == 0) fails.push_back("no ghosts");
          for (const auto& f : fails) {
            std::fprintf(stderr, "FAIL %d ranks, %s, rank %d: %s\n", comm.size(), c.name, comm.rank(), f.c_str());
            failed = 1;
          }
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "FAIL %d ranks, %s, rank %d: %s\n", comm.size(), c.name, comm.rank(), e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);  // the other ranks would wait for this one
      }
    }
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (comm.rank() == 0)
      std::printf("mpi_decomposed_simulation on %d ranks: %s\n", comm.size(),
                  any ? "FAILED" : "bitwise the serial run");
    failed = any;
  }
  MPI_Finalize();
  return failed;
}
