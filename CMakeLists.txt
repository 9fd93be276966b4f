cmake_minimum_required(VERSION 3.20)
project(softpath VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static layers are linked into the Python module (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOFTPATH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(SOFTPATH_BUILD_TESTS "Build the tests and benchmarks" ON)
option(SOFTPATH_FUZZ "Build only the libFuzzer targets of tests/fuzz (requires clang)" OFF)
option(SOFTPATH_PYTHON "Build the Python module (import softpath; needs pybind11-dev python3-dev)" ON)
option(SOFTPATH_ASSIMP "Read COLLADA, glTF, 3DS, FBX, ... meshes through Assimp (needs libassimp-dev)" ON)
option(SOFTPATH_WERROR "Treat compiler warnings in softpath's own code as errors (CI)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths relative to the source tree, so that another clone of the project hits the same cache.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${CCACHE_PROGRAM})
endif()

# Warnings for the project's own targets only (CGAL/OMPL headers are system headers).
add_library(softpath_warnings INTERFACE)
target_compile_options(softpath_warnings INTERFACE -Wall -Wextra)
if(SOFTPATH_WERROR)
  target_compile_options(softpath_warnings INTERFACE -Werror)
endif()
if(SOFTPATH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis sees through the sanitizer's instrumentation poorly: under ASan g++ 12
  # reports std::regex's own std::function members (geometry/OffChecks.cpp) as maybe uninitialised. The
  # Release build keeps the warning, as an error in CI.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(softpath_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GNUInstallDirs)
# Installed headers keep their layer folders: #include "core/Config.h" (cmake/Install.cmake).
set(SOFTPATH_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/softpath)
include(cmake/Dependencies.cmake)

if(SOFTPATH_FUZZ)
  # The fuzz build holds the input readers and the layers they need, under ASan and UBSan.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SOFTPATH_FUZZ=ON needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  # The config loader takes its choice lists from the registries of the layers below it.
  add_subdirectory(core)
  add_subdirectory(geometry)
  add_subdirectory(solvers)
  add_subdirectory(planning)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(solvers)
add_subdirectory(planning)
add_subdirectory(experiments)
add_subdirectory(viewer)
add_subdirectory(python)
include(cmake/Install.cmake)
if(SOFTPATH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
