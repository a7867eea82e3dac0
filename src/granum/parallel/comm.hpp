// Comm: the communication object of a run (docs/parallel.md): what the ranks of a decomposed run
// say to each other, as whole byte messages, so that migration, halos and reductions are written
// once over this interface and run unchanged on one rank, on in-process ranks (tests) and on MPI.
//
// Implementations: SerialComm (one rank; every message goes to itself), LocalComm (N ranks as
// threads of one process, parallel/local_comm.hpp) and MpiComm (parallel/mpi_comm.hpp, when built
// with MPI). Calls are collective: every rank makes the same calls in the same order. A call is a
// virtual call per message exchange, a few per step, never per grain or contact.
//
// Reductions are exact and independent of the rank count: the values of all ranks are gathered
// and joined in rank order (max and min of doubles, sums of integers), never a floating-point sum
// whose order depends on the decomposition.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace granum::parallel {

using Bytes = std::vector<std::byte>;

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;

  // All-to-all: out[r] is the message to rank r (out.size() == size(), empty messages allowed);
  // returns in[r], the message rank r sent to this one.
  virtual std::vector<Bytes> exchange(std::vector<Bytes> out) = 0;
  // Every rank's `mine`, in rank order.
  virtual std::vector<Bytes> allgather(const Bytes& mine) = 0;

  // Exact reductions over the ranks: here built on allgather; an implementation may use its own
  // (MpiComm: MPI_Allreduce, exact for a max, a min and integer sums in any order).
  virtual double max(double v);
  virtual double min(double v);
  virtual std::int64_t sum(std::int64_t v);
  // Element-wise integer sums of equal-length vectors.
  virtual std::vector<std::int64_t> sum(const std::vector<std::int64_t>& v);
};

// One rank: the serial run.
class SerialComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<Bytes> exchange(std::vector<Bytes> out) override;
  std::vector<Bytes> allgather(const Bytes& mine) override { return {mine}; }
};

// Packing trivially copyable values into messages and reading them back in the same order.
class Writer {
 public:
  explicit Writer(Bytes& b) : b_(b) {}
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = b_.size();
    b_.resize(at + sizeof(T));
    std::memcpy(b_.data() + at, &v, sizeof(T));
  }

 private:
  Bytes& b_;
};

class Reader {
 public:
  explicit Reader(const Bytes& b) : b_(b) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > b_.size()) throw std::logic_error("parallel::Reader: message shorter than its contents");
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  bool done() const { return at_ == b_.size(); }

 private:
  const Bytes& b_;
  std::size_t at_ = 0;
};

}  // namespace granum::parallel
