#pragma once
// Private to app: threads started once that run the frames' redraws beside the caller, so that no
// frame pays for starting a thread (~50-100 us each, more on a loaded machine).
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace crumple::app {

class WorkerPool {
 public:
  // workers >= 0; with 0, run() returns at once and the caller does all the work.
  explicit WorkerPool(int workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return int(threads_.size()); }
  // Every worker runs job() once, beside the caller (on any CPU but callerCpu, when there is
  // another); returns at once. The job shares its work out itself (each call takes what is left).
  // Call wait() before the next run().
  void run(std::function<void()> job, int callerCpu);
  // Until every worker has returned from the job; their CPU time on it, ms.
  double wait();

 private:
  void work();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> job_;
  uint64_t generation_ = 0;  // one per run()
  int busy_ = 0;             // workers still in the job
  int callerCpu_ = -1;
  double cpuMs_ = 0.0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace crumple::app
