find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per layer: tests/<layer>/*.cpp.
function(softpath_layer_tests layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${layer}_tests ${sources})
  target_link_libraries(${layer}_tests PRIVATE ${ARGN} nlohmann_json::nlohmann_json GTest::gtest_main softpath_warnings)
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
# Whole scenarios through the real binary (label scenario): the binary must be built first.
softpath_layer_tests(scenario softpath_experiments)
# The fuzz targets' seed corpora and crash regressions (tests/fuzz/regressions/), replayed.
softpath_layer_tests(fuzz softpath_experiments)

# The independent frame check (support/FrameCheck.h) over finished runs' output directories, for
# the contact measurements of docs/contact.md: `softpath_frame_check OUT_DIR...`.
add_executable(softpath_frame_check support/frame_check_main.cpp)
target_link_libraries(softpath_frame_check PRIVATE nlohmann_json::nlohmann_json softpath_warnings)
target_include_directories(softpath_frame_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(softpath_frame_check PRIVATE SOFTPATH_BINARY="$<TARGET_FILE:softpath>")

find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(bench_sources)
  add_executable(softpath_bench ${bench_sources})
  target_link_libraries(softpath_bench PRIVATE softpath_experiments nlohmann_json::nlohmann_json benchmark::benchmark fcl softpath_warnings)
  target_compile_definitions(softpath_bench PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(softpath_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The Bullet peer of Ball in Cup (bench/peer/, docs/peer-benchmark.md), for
# experiments/peer_benchmark.py: built when Debian's libbullet-dev is installed, benchmark only,
# never linked into softpath; not in sanitizer trees, whose flags would instrument Bullet's inline
# headers (the peer is a measurement, not code of ours under test).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND AND NOT SOFTPATH_SANITIZE)
  pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet)
endif()
if(BULLET_FOUND)
  add_executable(softpath_bullet_peer bench/peer/bullet_ball_in_cup.cpp)
  target_link_libraries(softpath_bullet_peer PRIVATE PkgConfig::BULLET Eigen3::Eigen nlohmann_json::nlohmann_json softpath_warnings)
  # The script and the peer on one Ball in Cup run at one step (not a measurement: that is the
  # script's own, docs/peer-benchmark.md).
  if(EXISTS /usr/bin/python3)
    add_test(NAME bench_bullet_peer
             COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/experiments/peer_benchmark.py --runs 1
                     --dts 0.004 --binary $<TARGET_FILE:softpath>
                     --peer $<TARGET_FILE:softpath_bullet_peer> --out ${CMAKE_CURRENT_BINARY_DIR}/peer_benchmark)
    set_tests_properties(bench_bullet_peer PROPERTIES LABELS bench TIMEOUT 300
                         PASS_REGULAR_EXPRESSION "ratio \\(no-gas\\): Bullet.s penetration-free run")
  endif()
endif()

# docs/config-reference.md's generated tables against the field tables (also test_config_fields.cpp).
add_test(NAME experiments_config_reference
         COMMAND $<TARGET_FILE:softpath> config-reference ${PROJECT_SOURCE_DIR}/docs/config-reference.md)
set_tests_properties(experiments_config_reference PROPERTIES LABELS experiments)

# The Python tools of experiments/ (plot_run.py, run_scenarios.py) on a real Ball in Cup run, with
# the system interpreter their shebang names; skipped (77) without matplotlib and numpy.
if(EXISTS /usr/bin/python3)
  add_test(NAME experiments_scripts
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/test_scripts.py
                   --binary $<TARGET_FILE:softpath> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(experiments_scripts PROPERTIES LABELS experiments SKIP_RETURN_CODE 77 TIMEOUT 120)
  # The benchmark corpus generator (closed scenes, measured passages against the formulas,
  # deterministic output) and its runner on one short case, with the frame check on a crafted frame.
  add_test(NAME experiments_benchmark
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/test_benchmark.py
                   --binary $<TARGET_FILE:softpath> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(experiments_benchmark PROPERTIES LABELS experiments SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# Browser test of `softpath view` (label browser): a real Ball in Cup run, its viewer.html in
# Debian's headless Chromium through playwright-core (tests/browser/viewer_test.cjs). It needs
# node, the viewer bundle (npm) and /usr/bin/chromium: scripts/install-deps.sh installs them, and
# without them the test fails saying so rather than passing unseen.
# Not in a sanitizer build: they test the page, in the Release tree, and the 20 000-step run and
# the load-time limit mean nothing under ASan (test_viewer.cpp covers view's C++ there).
find_program(SOFTPATH_TEST_NODE NAMES node nodejs)
set(SOFTPATH_TEST_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium for the browser tests")
if(SOFTPATH_SANITIZE)
  message(STATUS "browser tests: not registered in a sanitizer build (SOFTPATH_SANITIZE=ON)")
elseif(SOFTPATH_TEST_NODE AND SOFTPATH_VIEWER_AVAILABLE)
  add_test(NAME browser.viewer
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${PROJECT_BINARY_DIR}/viewer/node_modules
            ${SOFTPATH_TEST_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_test.cjs
            --softpath $<TARGET_FILE:softpath> --config ${PROJECT_SOURCE_DIR}/experiments/ball_in_cup.yaml
            --viewer-src ${PROJECT_SOURCE_DIR}/viewer --chromium ${SOFTPATH_TEST_CHROMIUM})
  # Size and load time of the viewer of a 20 000-step run; alone, so that the timing is its own.
  add_test(NAME browser.viewer_large
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${PROJECT_BINARY_DIR}/viewer/node_modules
            ${SOFTPATH_TEST_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_large_test.cjs
            --softpath $<TARGET_FILE:softpath> --config ${PROJECT_SOURCE_DIR}/experiments/ball_in_cup.yaml
            --viewer-src ${PROJECT_SOURCE_DIR}/viewer --chromium ${SOFTPATH_TEST_CHROMIUM})
  set_tests_properties(browser.viewer_large PROPERTIES LABELS browser TIMEOUT 300 RUN_SERIAL TRUE)
  set_tests_properties(browser.viewer PROPERTIES LABELS browser TIMEOUT 300)
else()
  add_test(NAME browser.viewer COMMAND sh -c
    "echo 'browser.viewer needs node, npm and chromium: bash scripts/install-deps.sh, then reconfigure'; exit 1")
  set_tests_properties(browser.viewer PROPERTIES LABELS browser)
endif()

# `softpath sweep --slurm` on a real single-node Slurm started by scripts/slurm-local.sh (Debian's
# slurm-wlm and munge, scripts/install-deps.sh). Its own watchdog stops it after 120 s and shuts
# the cluster down; the ctest timeout is the backstop. Not in a sanitizer build: it tests the
# job array and the cluster's life cycle, in the Release tree; under ASan it would only be slower
# (test_slurm_array.cpp covers --slurm and --merge there with a stand-in sbatch).
if(SOFTPATH_SANITIZE)
  message(STATUS "cluster test: not registered in a sanitizer build (SOFTPATH_SANITIZE=ON)")
else()
  add_test(NAME cluster_slurm_sweep
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm_sweep.sh $<TARGET_FILE:softpath> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cluster_slurm_sweep PROPERTIES LABELS cluster TIMEOUT 240 RESOURCE_LOCK slurm_ports)
endif()

# softpath as a library: install into a temporary prefix, compile every installed header alone,
# build examples/consumer with find_package(softpath) against it and run Ball in Cup
# (docs/library.md). Offline: the consumer finds only what is installed on the machine.
set(softpath_consumer_flags "")
if(SOFTPATH_SANITIZE)
  set(softpath_consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install.consume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install_consume.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} ${CMAKE_GENERATOR}
                 "${softpath_consumer_flags}")
set_tests_properties(install.consume PROPERTIES LABELS install TIMEOUT 600)

# The Python module (label python, docs/python.md): Ball in Cup from Python against the CLI,
# bad input, callbacks, Ctrl-C and the GIL, with PYTHONPATH at the build tree's package. With
# SOFTPATH_PYTHON=ON but no pybind11 the test fails saying so rather than passing unseen; a
# sanitizer build has no module (python/CMakeLists.txt).
if(SOFTPATH_PYTHON_AVAILABLE)
  add_test(NAME python.module
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                   ${SOFTPATH_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_softpath.py
                   --binary $<TARGET_FILE:softpath> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.module PROPERTIES LABELS python TIMEOUT 300)
elseif(SOFTPATH_PYTHON AND NOT SOFTPATH_SANITIZE)
  add_test(NAME python.module COMMAND sh -c
    "echo 'python.module needs pybind11-dev and python3-dev: bash scripts/install-deps.sh, then reconfigure'; exit 1")
  set_tests_properties(python.module PROPERTIES LABELS python)
endif()
