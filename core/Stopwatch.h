#pragma once
// Wall-clock seconds since a time point of the steady clock: the phase timings of a run.
#include <chrono>

namespace softpath::core {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace softpath::core
