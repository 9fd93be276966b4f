find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per layer: tests/<layer>/*.cpp.
function(softpath_layer_tests layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${layer}_tests ${sources})
  target_link_libraries(${layer}_tests PRIVATE ${ARGN} GTest::gtest_main softpath_warnings)
  target_include_directories(${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${layer}_tests PRIVATE
    SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SOFTPATH_BINARY="$<TARGET_FILE:softpath>")
  gtest_discover_tests(${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endfunction()

softpath_layer_tests(core softpath_core)
softpath_layer_tests(geometry softpath_geometry)
softpath_layer_tests(solvers softpath_solvers softpath_geometry)
softpath_layer_tests(planning softpath_planning)
softpath_layer_tests(experiments softpath_experiments)
# The fuzz targets' seed corpora and crash regressions (tests/fuzz/regressions/), replayed.
softpath_layer_tests(fuzz softpath_experiments)

find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(bench_sources)
  add_executable(softpath_bench ${bench_sources})
  target_link_libraries(softpath_bench PRIVATE softpath_experiments benchmark::benchmark fcl softpath_warnings)
  target_compile_definitions(softpath_bench PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(softpath_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
