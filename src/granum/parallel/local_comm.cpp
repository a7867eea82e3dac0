#include "granum/parallel/local_comm.hpp"

#include <exception>
#include <thread>

namespace granum::parallel {

void LocalComm::run(int ranks, const std::function<void(Comm&)>& f) {
  if (ranks < 1) throw std::invalid_argument("LocalComm::run: at least one rank");
  Hub hub(ranks);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      LocalComm c(&hub, r);
      try {
        f(c);
      } catch (...) {
        errors[static_cast<std::size_t>(r)] = std::current_exception();
        hub.sync.arrive_and_drop();
      }
    });
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

std::vector<Bytes> LocalComm::exchange(std::vector<Bytes> out) {
  const int n = hub_->n;
  if (static_cast<int>(out.size()) != n) throw std::logic_error("LocalComm::exchange: one message per rank expected");
  for (int r = 0; r < n; ++r)
    hub_->box[static_cast<std::size_t>(rank_ * n + r)] = std::move(out[static_cast<std::size_t>(r)]);
  hub_->sync.arrive_and_wait();
  std::vector<Bytes> in(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r)
    in[static_cast<std::size_t>(r)] = std::move(hub_->box[static_cast<std::size_t>(r * n + rank_)]);
  hub_->sync.arrive_and_wait();  // every box read before the next call writes
  return in;
}

std::vector<Bytes> LocalComm::allgather(const Bytes& mine) {
  const int n = hub_->n;
  hub_->box[static_cast<std::size_t>(rank_ * n + rank_)] = mine;
  hub_->sync.arrive_and_wait();
  std::vector<Bytes> all(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) all[static_cast<std::size_t>(r)] = hub_->box[static_cast<std::size_t>(r * n + r)];
  hub_->sync.arrive_and_wait();
  return all;
}

}  // namespace granum::parallel
