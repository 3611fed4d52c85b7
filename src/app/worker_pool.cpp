#include "worker_pool.hpp"

#include "frame_clock.hpp"

#include <sched.h>

namespace crumple::app {

namespace {

// The workers are there to run beside their caller, so they run anywhere but on the caller's CPU
// (left to the scheduler, a helper started on that CPU in most frames, sharing it with the caller
// busy presenting). A loop held to one CPU (--cpu) leaves no other: the kernel keeps what is
// allowed of the set, and the worker stays where it is.
void runBesides(int callerCpu) {
  cpu_set_t others;
  CPU_ZERO(&others);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (cpu != callerCpu) CPU_SET(cpu, &others);
  sched_setaffinity(0, sizeof others, &others);
}

}  // namespace

WorkerPool::WorkerPool(int workers) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::run(std::function<void()> job, int callerCpu) {
  if (threads_.empty()) return;
  {
    const std::lock_guard lock(mutex_);
    job_ = std::move(job);
    callerCpu_ = callerCpu;
    busy_ = size();
    cpuMs_ = 0.0;
    ++generation_;
  }
  wake_.notify_all();
}

double WorkerPool::wait() {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return busy_ == 0; });
  return cpuMs_;
}

void WorkerPool::work() {
  uint64_t seen = 0;
  int besides = -2;  // the caller CPU this thread's affinity avoids; none yet
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    const std::function<void()> job = job_;
    const int callerCpu = callerCpu_;
    lock.unlock();
    if (callerCpu != besides) runBesides(besides = callerCpu);
    const double cpuStart = threadCpuMs();
    job();
    const double cpu = threadCpuMs() - cpuStart;
    lock.lock();
    cpuMs_ += cpu;
    if (--busy_ == 0) done_.notify_all();
  }
}

}  // namespace crumple::app
