#include "granum/parallel/mpi_comm.hpp"

#include <limits>
#include <string>

namespace granum::parallel {

namespace {
void ok(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw std::runtime_error(std::string("MPI: ") + what +
                             " failed: " + std::string(msg, static_cast<std::size_t>(len)));
  }
}

// MPI counts and displacements are int: a rank's messages of one call stay below 2 GiB.
int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI: " + std::to_string(n) + " bytes in one exchange, more than MPI's int counts hold");
  return static_cast<int>(n);
}
}  // namespace

MpiComm::MpiComm(MPI_Comm c) : comm_(c) {
  ok(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  ok(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
  // errors come back as codes (thrown above), not an abort inside MPI
  ok(MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
}

std::vector<Bytes> MpiComm::exchange(std::vector<Bytes> out) {
  const auto n = static_cast<std::size_t>(size_);
  if (out.size() != n) throw std::logic_error("MpiComm::exchange: one message per rank expected");
  std::vector<int> send_n(n), recv_n(n), send_at(n), recv_at(n);
  std::size_t total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    send_n[r] = as_count(out[r].size());
    send_at[r] = as_count(total);
    total += out[r].size();
  }
  Bytes send(total);
  for (std::size_t r = 0; r < n; ++r)
    if (!out[r].empty()) std::memcpy(send.data() + send_at[r], out[r].data(), out[r].size());
  ok(MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
  std::size_t in_total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    recv_at[r] = as_count(in_total);
    in_total += static_cast<std::size_t>(recv_n[r]);
  }
  Bytes recv(in_total);
  ok(MPI_Alltoallv(send.data(), send_n.data(), send_at.data(), MPI_BYTE, recv.data(), recv_n.data(), recv_at.data(),
                   MPI_BYTE, comm_),
     "MPI_Alltoallv");
  std::vector<Bytes> in(n);
  for (std::size_t r = 0; r < n; ++r) in[r].assign(recv.begin() + recv_at[r], recv.begin() + recv_at[r] + recv_n[r]);
  return in;
}

std::vector<Bytes> MpiComm::allgather(const Bytes& mine) {
  const auto n = static_cast<std::size_t>(size_);
  int my_n = as_count(mine.size());
  std::vector<int> counts(n), at(n);
  ok(MPI_Allgather(&my_n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "MPI_Allgather");
  std::size_t total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    at[r] = as_count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  Bytes all(total);
  ok(MPI_Allgatherv(mine.data(), my_n, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, comm_),
     "MPI_Allgatherv");
  std::vector<Bytes> out(n);
  for (std::size_t r = 0; r < n; ++r) out[r].assign(all.begin() + at[r], all.begin() + at[r] + counts[r]);
  return out;
}

double MpiComm::max(double v) {
  double out = v;
  ok(MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce (max)");
  return out;
}

double MpiComm::min(double v) {
  double out = v;
  ok(MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MIN, comm_), "MPI_Allreduce (min)");
  return out;
}

std::int64_t MpiComm::sum(std::int64_t v) {
  std::int64_t out = v;
  ok(MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "MPI_Allreduce (sum)");
  return out;
}

std::vector<std::int64_t> MpiComm::sum(const std::vector<std::int64_t>& v) {
  // the lengths must agree (a mismatch would be a wrong collective, not a sum)
  const std::int64_t n = static_cast<std::int64_t>(v.size());
  if (max(static_cast<double>(n)) != min(static_cast<double>(n)))
    throw std::logic_error("MpiComm::sum: vectors of different lengths on the ranks");
  std::vector<std::int64_t> out(v.size());
  ok(MPI_Allreduce(v.data(), out.data(), as_count(v.size()), MPI_INT64_T, MPI_SUM, comm_), "MPI_Allreduce (sum)");
  return out;
}

}  // namespace granum::parallel
