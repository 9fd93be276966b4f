#pragma once
// Starting the real binary as a process of its own, for the tests that signal it or run two at
// once: spawn, wait with a limit, and count an OBJ file's vertices.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "experiments/Process.h"

namespace softpath::test_support {

namespace fs = std::filesystem;

// Starts `softpath ARGS...` with stdout and stderr into `log`; returns its pid.
// With `blocked`, the stop signals start blocked, as a sweep starts its runs (SweepRunner.cpp).
inline pid_t spawnSoftpath(std::vector<std::string> args, const fs::path& log,
                           bool blocked = false) {
  softpath::experiments::SpawnSpec spec;
  spec.argv = std::move(args);
  spec.argv.insert(spec.argv.begin(), SOFTPATH_BINARY);
  spec.output_file = log.string();
  spec.block_stop_signals = blocked;
  return softpath::experiments::spawnProcess(spec);
}

// Waits up to `limit` for `pid` to end; kills it and returns -1 if it does not, else its status.
inline int waitOrKill(pid_t pid, std::chrono::seconds limit) {
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t w = 0;
  while ((w = waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() - t0 < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (w == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return status;
}

// The vertex rows of an OBJ file, as text.
inline int objVertices(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind("v ", 0) == 0;
  return n;
}

}  // namespace softpath::test_support
