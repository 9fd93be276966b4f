#include "solvers/ThreadPinning.h"

#include <dlfcn.h>

#include <cstdlib>
#include <initializer_list>

extern "C" void omp_set_num_threads(int);

namespace softpath::solvers {

bool pinThreadsInEnvironment() {
  if (std::getenv("SOFTPATH_THREADS_SET")) return false;
  setenv("SOFTPATH_THREADS_SET", "1", 1);
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  setenv("OMP_NUM_THREADS", "1", 0);
  setenv("OMP_THREAD_LIMIT", "1", 0);  // CHOLMOD asks for its own thread count in places
  return true;
}

void pinLoadedLibraryThreads() {
  for (const char* lib : {"libopenblas.so.0", "libblas.so.3", "liblapack.so.3"}) {
    void* handle = dlopen(lib, RTLD_LAZY | RTLD_NOLOAD);
    if (!handle) continue;
    if (auto set = reinterpret_cast<void (*)(int)>(dlsym(handle, "openblas_set_num_threads"))) set(1);
    dlclose(handle);
  }
  omp_set_num_threads(1);
}

}  // namespace softpath::solvers
