# libFuzzer targets (SOFTPATH_FUZZ=ON, clang): the config loader, the mesh readers (CGAL's four and
# Assimp's COLLADA and GLB), the viewer's
# JSON and OBJ readers and the sweep file, built
# from their own sources over the layers they need (the loader's choice lists come from the
# planning registries; the mesh readers are geometry's), under ASan and UBSan.
# Run them with tests/fuzz/run.sh (docs/failure-modes.md).
# The config loader, the sweep file, the viewer's readers and what they call: every experiments
# source but the two programs.
file(GLOB softpath_fuzz_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/*.cpp)
list(REMOVE_ITEM softpath_fuzz_sources ${PROJECT_SOURCE_DIR}/experiments/main.cpp
     ${PROJECT_SOURCE_DIR}/experiments/launch.cpp)
add_library(softpath_fuzz_inputs STATIC ${softpath_fuzz_sources} ${CMAKE_CURRENT_SOURCE_DIR}/FuzzTargets.cpp)
target_compile_definitions(softpath_fuzz_inputs PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SOFTPATH_VERSION="${PROJECT_VERSION}" SOFTPATH_VIEWER_BUILD_DIR="${PROJECT_BINARY_DIR}/viewer")
target_include_directories(softpath_fuzz_inputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(softpath_fuzz_inputs PUBLIC softpath_planning softpath_geometry softpath_core nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp CGAL::CGAL softpath_warnings)
foreach(target config obj off stl ply dae glb viewer_json viewer_obj sweep)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/targets/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE softpath_fuzz_inputs softpath_warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
