// Team (team.hpp): workers that spin between loops, then sleep.
#include "granum/core/team.hpp"

#include <omp.h>

#include <chrono>
#include <cstdlib>
#include <string_view>

namespace granum {

namespace {

// Spin iterations between clock reads, and how long a worker spins before it sleeps. A plain load
// loop, no pause instruction: on the project's virtual machine `pause` exits to the hypervisor and
// quadruples the hand-over time (bench/README.md).
constexpr int kSpinsPerCheck = 2048;
constexpr auto kSpinFor = std::chrono::microseconds(1000);  // OMP_WAIT_POLICY=passive: no spin
// The caller waiting for the workers yields its core after this many spins: with more threads
// than free cores (ctest -j, a second run) a worker may be waiting for this very core.
constexpr long kCallerSpins = 1L << 16;

}  // namespace

Team::Team(int threads) {
  threads_ = threads > 0 ? threads : omp_get_max_threads();
  // As libgomp reads it: "passive" workers sleep as soon as a loop is done (a loaded machine).
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  passive_ = policy && (std::string_view(policy) == "passive" || std::string_view(policy) == "PASSIVE");
  if (threads_ < 1) threads_ = 1;
  replies_ = std::make_unique<Reply[]>(static_cast<std::size_t>(threads_));
  errors_.resize(static_cast<std::size_t>(threads_));
  workers_.reserve(static_cast<std::size_t>(threads_ - 1));
  for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { work(t); });
}

Team::~Team() {
  order_.stop.store(true, std::memory_order_seq_cst);
  order_.generation.fetch_add(1, std::memory_order_seq_cst);
  order_.generation.notify_all();
  for (auto& w : workers_) w.join();
}

void Team::dispatch(std::size_t n, const std::size_t* at, Job job, void* ctx) {
  loop_.job = job;
  loop_.ctx = ctx;
  loop_.n = n;
  loop_.at = at;
  // seq_cst on both sides (here and in work()): either this load sees a worker counted as asleep
  // and wakes it, or that worker's wait() sees the new generation.
  const unsigned gen = order_.generation.fetch_add(1, std::memory_order_seq_cst) + 1;
  if (sleepers_.v.load(std::memory_order_seq_cst) > 0) order_.generation.notify_all();
  try {
    job(ctx, 0, at ? at[0] : 0, at ? at[1] : share_begin(n, threads_, 1));
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  for (int t = 1; t < threads_; ++t)
    for (long s = 0; replies_[static_cast<std::size_t>(t)].done.load(std::memory_order_acquire) != gen; ++s)
      if (s >= kCallerSpins) std::this_thread::yield();
  for (auto& e : errors_)
    if (e) {
      std::exception_ptr first = e;
      for (auto& x : errors_) x = nullptr;
      busy_.store(false, std::memory_order_release);
      std::rethrow_exception(first);
    }
}

void Team::work(int t) {
  const int parts = threads_;
  Reply& reply = replies_[static_cast<std::size_t>(t)];
  unsigned seen = 0;  // the generation at construction: a loop dispatched before this thread ran is not missed
  for (;;) {
    unsigned g = order_.generation.load(std::memory_order_acquire);
    auto since = std::chrono::steady_clock::now();
    while (g == seen) {
      for (int s = 0; s < kSpinsPerCheck && g == seen; ++s) g = order_.generation.load(std::memory_order_acquire);
      if (g != seen) break;
      if (passive_ || std::chrono::steady_clock::now() - since > kSpinFor) {
        sleepers_.v.fetch_add(1, std::memory_order_seq_cst);
        order_.generation.wait(seen, std::memory_order_seq_cst);
        sleepers_.v.fetch_sub(1, std::memory_order_seq_cst);
        since = std::chrono::steady_clock::now();
      }
      g = order_.generation.load(std::memory_order_acquire);
    }
    seen = g;
    if (order_.stop.load(std::memory_order_acquire)) return;
    const std::size_t n = loop_.n;
    const std::size_t* at = loop_.at;
    try {
      loop_.job(loop_.ctx, t, at ? at[t] : share_begin(n, parts, t), at ? at[t + 1] : share_begin(n, parts, t + 1));
    } catch (...) {
      errors_[static_cast<std::size_t>(t)] = std::current_exception();
    }
    reply.done.store(g, std::memory_order_release);
  }
}

}  // namespace granum
