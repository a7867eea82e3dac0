// MpiComm: the communication object over MPI (OpenMPI), one process a rank. Messages are whole
// byte buffers: an all-to-all of their sizes, then of their bytes (MPI_Alltoallv); gathers
// likewise. Built only with GRANUM_MPI (CMake finds libopenmpi-dev); the rest of granum never
// includes mpi.h.
#pragma once
#include <mpi.h>

#include "granum/parallel/comm.hpp"

namespace granum::parallel {

class MpiComm final : public Comm {
 public:
  // The ranks of `c` (MPI must be initialised, and stay so while this object is used).
  explicit MpiComm(MPI_Comm c = MPI_COMM_WORLD);
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<Bytes> exchange(std::vector<Bytes> out) override;
  std::vector<Bytes> allgather(const Bytes& mine) override;
  // One MPI_Allreduce each: a max, a min and an integer sum are exact in any order.
  double max(double v) override;
  double min(double v) override;
  std::int64_t sum(std::int64_t v) override;
  std::vector<std::int64_t> sum(const std::vector<std::int64_t>& v) override;

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
};

}  // namespace granum::parallel
