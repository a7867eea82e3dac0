// Team: a fixed set of threads that runs the loops of a time step, each thread one fixed
// contiguous share of the items (a static schedule), so that results never depend on timing.
//
// Why not OpenMP's `parallel for`: a step is a handful of loops of a few microseconds each on a
// small case (the demo's 500 grains take 32 us per step), and libgomp ends every parallel region
// and every barrier with a futex system call, even on one thread (1.8 us a loop on the project's
// virtual machine, 3.9-4.1 us with two threads; `bench_team`, bench/README.md). This team's
// workers spin on one counter between loops, so a loop costs a few cache-line hand-overs (1.3 us
// with two threads there, where one takes 230-260 ns), and on one thread a loop is a plain call. A worker that sees no loop for about a millisecond (a
// long serial stretch: output, a checkpoint) sleeps in std::atomic::wait and is woken by the next.
//
// The thread count is OpenMP's (omp_get_max_threads(): --threads, OMP_NUM_THREADS), read when
// the team is made; OMP_WAIT_POLICY=passive makes the workers sleep after every loop, as libgomp's.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

namespace granum {

class Team {
 public:
  // threads <= 0: omp_get_max_threads().
  explicit Team(int threads = 0);
  ~Team();
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  int size() const { return threads_; }

  // Thread t of the team runs f(t, lo, hi) for its share [lo, hi) of [0, n): the t-th of size()
  // near-equal contiguous ranges (share_begin), the same for every call with the same n. With
  // fewer than `min_items` items, on one thread, or when called from inside a loop of this team,
  // the caller runs f(0, 0, n) alone. Returns when every share is done; an exception thrown by a
  // share is rethrown here (the first one, by thread order).
  template <class F>
  void for_shares(std::size_t n, std::size_t min_items, F&& f) {
    run(n, nullptr, min_items, [&](int t, std::size_t lo, std::size_t hi) { f(t < 0 ? 0 : t, lo, hi); });
  }
  // As above with the shares given: share t is [at[t], at[t + 1]), where `at` holds size() + 1
  // ascending bounds from 0 to n (shares of equal work, rows split where the grains are). Bounds
  // of another n or team size are not used (share_begin is).
  template <class F>
  void for_shares(std::size_t n, const std::vector<std::size_t>& at, std::size_t min_items, F&& f) {
    run(n, fits(n, at), min_items, [&](int t, std::size_t lo, std::size_t hi) { f(t < 0 ? 0 : t, lo, hi); });
  }

  // As for_shares, where each share returns f(lo, hi), a value of T (trivially copyable, at most
  // 48 bytes); the values are combined with `join` in thread order, starting from `init`: the same
  // result on any thread count when join is exact (max, or).
  template <class T, class F, class Join>
  T reduce(std::size_t n, std::size_t min_items, T init, F&& f, Join&& join) {
    return reduce_in<T>(n, nullptr, min_items, init, f, join);
  }
  template <class T, class F, class Join>
  T reduce(std::size_t n, const std::vector<std::size_t>& at, std::size_t min_items, T init, F&& f, Join&& join) {
    return reduce_in<T>(n, fits(n, at), min_items, init, f, join);
  }

  // Start of share t of n items over `parts` shares: the rule for_shares uses.
  static std::size_t share_begin(std::size_t n, int parts, int t) {
    return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(parts);
  }

 private:
  const std::size_t* fits(std::size_t n, const std::vector<std::size_t>& at) const {
    return at.size() == static_cast<std::size_t>(threads_) + 1 && at.front() == 0 && at.back() == n ? at.data()
                                                                                                    : nullptr;
  }
  // f(t, lo, hi) per share, t = -1 when the caller runs [0, n) alone.
  template <class F>
  void run(std::size_t n, const std::size_t* at, std::size_t min_items, F&& f) {
    if (threads_ == 1 || n < min_items || n < 2 || busy_.exchange(true, std::memory_order_acquire)) {
      if (n > 0) f(-1, std::size_t{0}, n);
      return;
    }
    using Fn = std::remove_reference_t<F>;
    dispatch(
        n, at, [](void* ctx, int t, std::size_t lo, std::size_t hi) { (*static_cast<Fn*>(ctx))(t, lo, hi); },
        const_cast<void*>(static_cast<const void*>(&f)));
    busy_.store(false, std::memory_order_release);
  }
  template <class T, class F, class Join>
  T reduce_in(std::size_t n, const std::size_t* at, std::size_t min_items, T init, F& f, Join& join) {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= kSlotBytes);
    T out = init;
    bool shared = false;
    run(n, at, min_items, [&](int t, std::size_t lo, std::size_t hi) {
      const T v = f(lo, hi);
      if (t < 0) {
        out = join(out, v);
      } else {
        std::memcpy(slot(t), &v, sizeof(T));
        shared = true;
      }
    });
    if (shared)
      for (int t = 0; t < threads_; ++t) {
        T v;
        std::memcpy(&v, slot(t), sizeof(T));
        out = join(out, v);
      }
    return out;
  }

  static constexpr std::size_t kSlotBytes = 48;
  using Job = void (*)(void*, int, std::size_t, std::size_t);

  void dispatch(std::size_t n, const std::size_t* at, Job job, void* ctx);
  void work(int t);
  void* slot(int t) { return replies_[static_cast<std::size_t>(t)].value; }

  // The loop to run, written by the caller before it bumps the generation. Not in the line the
  // workers spin on: each store into a line another core is reading costs a transfer (a few hundred
  // nanoseconds on a virtual machine), so the caller's three stores hit a line of its own.
  struct alignas(64) Loop {
    Job job = nullptr;
    void* ctx = nullptr;
    std::size_t n = 0;
    const std::size_t* at = nullptr;  // the shares' bounds, or null: share_begin
  };
  struct alignas(64) Order {
    std::atomic<unsigned> generation{0};  // bumped once per loop; workers wait for it to change
    std::atomic<bool> stop{false};
  };
  // What a worker writes back: its share's reduction value, then the generation it finished.
  struct alignas(64) Reply {
    alignas(8) unsigned char value[kSlotBytes];
    std::atomic<unsigned> done{0};
  };
  struct alignas(64) Sleepers {
    std::atomic<unsigned> v{0};  // workers asleep in generation.wait()
  };

  int threads_ = 1;
  bool passive_ = false;  // OMP_WAIT_POLICY=passive
  std::atomic<bool> busy_{false};
  Order order_;
  Loop loop_;
  Sleepers sleepers_;
  std::unique_ptr<Reply[]> replies_;        // per thread (share 0's value only in replies_[0])
  std::vector<std::exception_ptr> errors_;  // per thread, for the loop in flight
  std::vector<std::thread> workers_;
};

}  // namespace granum
