#include "solvers/ThreadPinning.h"

#include <dlfcn.h>

#include <cstdlib>
#include <initializer_list>

extern "C" void omp_set_num_threads(int);

namespace softpath::solvers {

void pinLoadedLibraryThreads() {
  for (const char* lib : {"libopenblas.so.0", "libblas.so.3", "liblapack.so.3"}) {
    void* handle = dlopen(lib, RTLD_LAZY | RTLD_NOLOAD);
    if (!handle) continue;
    if (auto set = reinterpret_cast<void (*)(int)>(dlsym(handle, "openblas_set_num_threads")))
      set(1);
    dlclose(handle);
  }
  omp_set_num_threads(1);
}

}  // namespace softpath::solvers
