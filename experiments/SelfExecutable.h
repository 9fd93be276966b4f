#pragma once
// The path of the running softpath binary, for the commands that start it again: sweeps and
// Slurm job arrays run it per run, the viewer finds its bundle beside it, main re-executes it
// with the library thread counts pinned.
#include <string>

namespace softpath::experiments {

// /proc/self/exe resolved, or the launcher beside it (softpath) when this is softpath-core;
// "" when it cannot be read.
std::string selfExecutable();

// The same, for the commands that cannot go on without it: throws std::runtime_error when it
// cannot be read.
std::string requireSelfExecutable();

}  // namespace softpath::experiments
