// One evaluation as a separate process: `granum run CASE --set ... --out DIR -q --threads 1`,
// started with fork/exec from this program's own executable (/proc/self/exe; killed with
// the calibration through PR_SET_PDEATHSIG), its stdout and
// stderr into DIR/log.txt, waited for with waitpid and killed (SIGKILL) past its timeout. A crash,
// a blow-up or a timeout is a result, never an exception: the caller records it as failed.
// Callers on several threads run several at once; `Slots` bounds how many.
#pragma once
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

namespace granum::calibrate {

struct ProcessResult {
  int exit_code = -1;  // the exit status; 128 + signal when killed by one
  bool timed_out = false;
  bool interrupted = false;  // killed because `stop` was set
  double wall_seconds = 0;
};

// argv[0] is the program; runs it with its output into `log_file`; kills it when `stop` is set.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_file, double timeout_s,
                          const std::atomic<bool>* stop = nullptr);

// This program's executable (/proc/self/exe).
std::string self_executable();

// A counting semaphore: at most n holders at once.
class Slots {
 public:
  explicit Slots(int n) : free_(n) {}
  void acquire() {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return free_ > 0; });
    --free_;
  }
  void release() {
    {
      std::lock_guard<std::mutex> l(m_);
      ++free_;
    }
    cv_.notify_one();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  int free_;
};

}  // namespace granum::calibrate
