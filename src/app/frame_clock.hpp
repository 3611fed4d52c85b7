#pragma once
// Private to app: how the run loops measure time. Frames advance fixed simulated time; wall and
// CPU time are what they cost.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace crumple::app {

constexpr double kFrameSeconds = 1.0 / 60.0;  // simulated time of one --frames frame

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
inline double millisecondsSince(Clock::time_point start) { return 1e3 * secondsSince(start); }

// Adds the wall time of its scope to a total, ms.
class ScopedMs {
 public:
  explicit ScopedMs(double& total) : total_(total), start_(Clock::now()) {}
  ~ScopedMs() { total_ += millisecondsSince(start_); }
  ScopedMs(const ScopedMs&) = delete;
  ScopedMs& operator=(const ScopedMs&) = delete;

 private:
  double& total_;
  Clock::time_point start_;
};

// CPU time this thread has used, ms: unlike wall time it does not grow while other processes have
// the core, so it separates what a frame costs from what the machine's load adds.
inline double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

// Calls `serve(ms)` until `until` (at least once), so the network is handled while waiting for the
// next step or frame instead of sleeping through it.
template <typename Serve>
void serveUntil(Clock::time_point until, Serve&& serve) {
  do {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    serve(uint32_t(std::max<long long>(0, left)));
  } while (Clock::now() < until);
}

}  // namespace crumple::app
