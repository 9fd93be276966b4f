#pragma once
// The signals that end a run cleanly (SIGINT, SIGTERM, SIGHUP), blocked in the calling thread.
// Header-only: the launcher (launch.cpp) links nothing but the C library.
#include <signal.h>

namespace softpath::experiments {

inline constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

inline sigset_t stopSignalSet() {
  sigset_t s;
  sigemptyset(&s);
  for (int sig : kStopSignals) sigaddset(&s, sig);
  return s;
}

inline void blockStopSignals() {
  const sigset_t s = stopSignalSet();
  sigprocmask(SIG_BLOCK, &s, nullptr);
}

}  // namespace softpath::experiments
