#pragma once
// The benchmarks' one timing helper: thread CPU time (CLOCK_THREAD_CPUTIME_ID), so that other
// jobs on a loaded machine inflate the times as little as possible, and the best of a few
// repetitions of a body. Inputs: the number of repetitions (>= 1) and the body. Throws
// nothing of its own (whatever the body throws).
#include <algorithm>
#include <ctime>

namespace anisometric::bench {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The least thread CPU time of `repeats` runs of body() (at least one run).
template <class Body>
double best_cpu_seconds(int repeats, Body&& body) {
  double best = 1e300;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    const double t0 = thread_cpu_seconds();
    body();
    best = std::min(best, thread_cpu_seconds() - t0);
  }
  return best;
}

}  // namespace anisometric::bench
