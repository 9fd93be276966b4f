#pragma once
// Child processes: one way to start them for the sweep's runs, the Slurm commands, the figure
// renderer and the tests (posix_spawn, so that nothing runs between fork and exec).
#include <sys/types.h>

#include <atomic>
#include <string>
#include <vector>

#include "core/Processes.h"

namespace softpath::experiments {

struct SpawnSpec {
  std::vector<std::string> argv;  // argv[0] is the program: a path, or a name with search_path
  bool search_path = false;       // look argv[0] up in PATH
  bool stdin_null = true;         // stdin from /dev/null; false: inherited
  std::string output_file;  // stdout and stderr into this file (truncated); empty: see output_fd
  int output_fd = -1;       // stdout and stderr onto this descriptor; -1 with no file: inherited
  // The run starts with SIGINT, SIGTERM and SIGHUP blocked and unblocks them once it catches them
  // (experiments/main.cpp): a SIGTERM that comes while the child is still starting stays pending
  // and ends it with its output, instead of killing it.
  bool block_stop_signals = false;
  std::vector<std::string> environment;  // NAME=value entries; empty: this process's environment
};

// Starts the process. Returns its pid, or -1 with the error number in *error.
pid_t spawnProcess(const SpawnSpec& spec, int* error = nullptr);

// core::waitForProcess, here too for the callers that start processes with spawnProcess.
using core::waitForProcess;

}  // namespace softpath::experiments
