# Locates the heavy dependencies once; each layer links only what it wraps.
find_package(fcl REQUIRED)
find_package(CGAL REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Debian's SUNDIALS config also declares its PETSc/hypre targets but only needs OpenMP to load.
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixsparse sunlinsolklu)
# NLopt 2.7: NLopt::nlopt (the C library; nlopt.hpp is a header-only wrapper over it).
find_package(NLopt 2.7 REQUIRED)

# SuiteSparse 5.x ships no CMake config: find CHOLMOD and its companions by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(OPENBLAS_LIBRARY openblas REQUIRED)
add_library(softpath_cholmod INTERFACE)
target_include_directories(softpath_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(softpath_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY} ${OPENBLAS_LIBRARY} gomp)

add_library(softpath_ompl INTERFACE)
target_include_directories(softpath_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(softpath_ompl INTERFACE ${OMPL_LIBRARIES})
