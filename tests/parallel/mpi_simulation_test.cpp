// The cases of verify_decomposed_simulation (tests/parallel/simulation_cases.hpp) over MPI ranks
// (MpiComm), one process a rank, under mpiexec on 1 to 4 ranks (label mpi). Every rank also runs
// the serial case by itself, and rank 0 compares the gathered outcome of the decomposed run with
// it, bit for bit. The exit code is 1 when anything differs.
#include <mpi.h>

#include <cstdio>

#include "granum/parallel/mpi_comm.hpp"
#include "parallel/simulation_cases.hpp"

using namespace granum;

namespace {

// The outcome of every rank gathered by id (records, counts), walls from rank 0.
test::Outcome gather(const sim::Simulation& s, std::int64_t sampled, parallel::Comm& comm, std::size_t& records) {
  test::Outcome mine;
  test::collect(s, mine);
  parallel::Bytes b;
  parallel::Writer w(b);
  w.put(sampled);
  w.put(mine.contacts);
  w.put(mine.wall_contacts);
  w.put(mine.migrated);
  w.put(mine.ghosts);
  w.put(mine.bonds);
  for (const auto& [id, g] : mine.grains) w.put(g);
  test::Outcome all;
  all.walls = s.walls();
  records = 0;
  for (const parallel::Bytes& m : comm.allgather(b)) {
    parallel::Reader rd(m);
    all.sampled += rd.get<std::int64_t>();
    all.contacts += rd.get<std::int64_t>();
    all.wall_contacts += rd.get<std::int64_t>();
    all.migrated += rd.get<std::int64_t>();
    all.ghosts += rd.get<std::int64_t>();
    const auto bc = rd.get<sim::BondCounts>();
    all.bonds.intact += bc.intact;
    all.bonds.tension += bc.tension;
    all.bonds.shear += bc.shear;
    all.bonds.removed += bc.removed;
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
        const std::int64_t sampled = test::run_sampled(*s, c.steps, c.act);
        std::size_t records = 0;
        const test::Outcome got = gather(*s, sampled, comm, records);
        if (comm.rank() == 0) {
          std::vector<std::string> fails = test::differences(ref, got);
          if (records != got.grains.size()) fails.push_back("a grain is owned by two ranks");
          if (comm.size() > 1 && got.migrated == 0) fails.push_back("no grain crossed a cut");
          if (comm.size() > 1 && got.ghosts == 0) fails.push_back("no ghosts");
          for (const auto& f : fails) {
            std::fprintf(stderr, "FAIL %d ranks, %s: %s\n", comm.size(), c.name, f.c_str());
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
