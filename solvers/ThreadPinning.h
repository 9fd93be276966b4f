#pragma once
// OpenBLAS and OpenMP (CHOLMOD's supernodal factorisation) each start a pool of threads; on
// small systems and shared cores the pools made factorisations 4 to 7 times slower
// (docs/performance.md#threads). Both ways of pinning them to one thread live here.

#include <cstdlib>

namespace softpath::solvers {

// Sets OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and OMP_THREAD_LIMIT to 1 unless the user set them,
// and marks the environment as done. Returns false when it was done already (by an earlier call
// in this process or its parent), true when the caller should restart the process for the
// libraries, which read the variables when they load, to see them.
// Inline, so that the static launcher (experiments/launch.cpp), which links nothing, shares it.
inline bool pinThreadsInEnvironment() {
  if (std::getenv("SOFTPATH_THREADS_SET")) return false;
  setenv("SOFTPATH_THREADS_SET", "1", 1);
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  setenv("OMP_NUM_THREADS", "1", 0);
  setenv("OMP_THREAD_LIMIT", "1", 0);  // CHOLMOD asks for its own thread count in places
  return true;
}

// Pins every loaded copy of OpenBLAS (Debian's BLAS and LAPACK alternatives are separate copies,
// each with its own pool) and OpenMP to one thread, for a process that was not restarted.
void pinLoadedLibraryThreads();

}  // namespace softpath::solvers
