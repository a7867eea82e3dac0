// The decomposition scenarios of unit_parallel over MPI ranks (MpiComm): run by ctest under
// mpiexec on 1 to 4 ranks (label mpi; 3 and 4 oversubscribe a 2-core machine). Each rank prints
// its failures; the exit code is 1 on any rank that saw one.
#include <mpi.h>

#include <cstdio>

#include "granum/parallel/mpi_comm.hpp"
#include "parallel/decomposition_scenario.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int failed = 0;
  {
    granum::parallel::MpiComm comm;
    for (const auto& c : granum::test::decomposition_cases()) {
      try {
        for (const auto& f : granum::test::run_decomposition(comm, c)) {
          std::fprintf(stderr, "FAIL %d ranks, %s\n", comm.size(), f.c_str());
          failed = 1;
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "FAIL %d ranks, %s, rank %d: %s\n", comm.size(), c.name, comm.rank(), e.what());
        failed = 1;
        MPI_Abort(MPI_COMM_WORLD, 1);  // the other ranks would wait for this one
      }
    }
    for (const auto& f : granum::test::run_sum_by_id(comm)) {
      std::fprintf(stderr, "FAIL %d ranks, %s\n", comm.size(), f.c_str());
      failed = 1;
    }
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (comm.rank() == 0) std::printf("mpi_parallel on %d ranks: %s\n", comm.size(), any ? "FAILED" : "all passed");
    failed = any;
  }
  MPI_Finalize();
  return failed;
}
