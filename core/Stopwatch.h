#pragma once
// Clocks: wall-clock seconds since a time point of the steady clock (the phase timings of a
// run), and the local time stamp written into sweep tables and Slurm records.
#include <chrono>
#include <ctime>
#include <string>

namespace softpath::core {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Now as local ISO 8601 to the second, e.g. 2026-12-18T16:05:00.
inline std::string localTimestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

}  // namespace softpath::core
