// LocalComm: N ranks as N threads of one process, exchanging messages through shared memory. The
// tests run the decomposition code on 1 to 4 ranks with it, against a brute-force reference,
// without MPI; an MPI build runs the same code over MpiComm (parallel/mpi_comm.hpp).
#pragma once
#include <barrier>
#include <functional>

#include "granum/parallel/comm.hpp"

namespace granum::parallel {

class LocalComm final : public Comm {
 public:
  // Runs f(comm) on `ranks` threads, one per rank, and returns when all are done. An exception
  // thrown on a rank is rethrown here (the lowest rank's); that rank leaves the barrier, so the
  // others finish (with its messages missing) instead of waiting for it forever.
  static void run(int ranks, const std::function<void(Comm&)>& f);

  int rank() const override { return rank_; }
  int size() const override { return hub_->n; }
  std::vector<Bytes> exchange(std::vector<Bytes> out) override;
  std::vector<Bytes> allgather(const Bytes& mine) override;

 private:
  struct Hub {
    explicit Hub(int ranks) : n(ranks), sync(ranks), box(static_cast<std::size_t>(ranks * ranks)) {}
    int n;
    std::barrier<> sync;
    std::vector<Bytes> box;  // box[from * n + to]
  };
  LocalComm(Hub* hub, int rank) : hub_(hub), rank_(rank) {}
  Hub* hub_;
  int rank_;
};

}  // namespace granum::parallel
