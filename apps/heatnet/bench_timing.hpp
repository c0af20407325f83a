#pragma once
// Timing for the `heatnet bench` subcommands: best of several runs after a warm-up, in wall
// time and in this process's CPU time.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <functional>

namespace heatnet::cli {

using Clock = std::chrono::steady_clock;

// This process's CPU time over all its threads. On a software device (lavapipe) the
// kernels run on this process's threads, so work per CPU-second stays comparable when other
// jobs share the cores, where wall-clock rates swing 2-5x.
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

struct Timing {
  double wall = 1e30, cpu = 1e30;  // best of the runs, each
};

// Best of `repeats` timings after one warm-up run (which also builds the pipelines).
inline Timing best_seconds(int repeats, const std::function<void()>& fn) {
  fn();
  Timing best;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    double c0 = cpu_seconds();
    fn();
    best.cpu = std::min(best.cpu, cpu_seconds() - c0);
    best.wall = std::min(best.wall, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

}  // namespace heatnet::cli
