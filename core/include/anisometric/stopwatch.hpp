#pragma once
// Wall-clock timing of the stages of a run: a steady clock and the seconds elapsed since a
// time point. Throws nothing.
#include <chrono>

namespace anisometric {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace anisometric
