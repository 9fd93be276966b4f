# libFuzzer targets (SOFTPATH_FUZZ=ON, clang): the config loader and the mesh readers, built
# from their own sources over the layers they need (the loader's choice lists come from the
# planning registries; the mesh readers are geometry's), under ASan and UBSan.
# Run them with tests/fuzz/run.sh (docs/failure-modes.md).
add_library(softpath_fuzz_inputs STATIC
  ${PROJECT_SOURCE_DIR}/experiments/ConfigLoader.cpp
  ${PROJECT_SOURCE_DIR}/experiments/ConfigOutput.cpp
  ${PROJECT_SOURCE_DIR}/experiments/ConfigOverrides.cpp
  ${PROJECT_SOURCE_DIR}/experiments/ConfigSchema.cpp
  ${PROJECT_SOURCE_DIR}/experiments/ConfigValues.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/FuzzTargets.cpp)
target_include_directories(softpath_fuzz_inputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(softpath_fuzz_inputs PUBLIC softpath_planning softpath_geometry softpath_core nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp CGAL::CGAL softpath_warnings)
foreach(target config obj off stl ply)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/targets/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE softpath_fuzz_inputs softpath_warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
