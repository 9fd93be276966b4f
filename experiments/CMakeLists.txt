include(GNUInstallDirs)
file(GLOB SOFTPATH_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SOFTPATH_EXPERIMENTS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/launch.cpp)
add_library(softpath_experiments STATIC ${SOFTPATH_EXPERIMENTS_SOURCES})
# nlohmann is header-only and no installed header includes it: nothing of it is exported.
target_link_libraries(softpath_experiments PUBLIC softpath_planning
                      PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                              $<BUILD_INTERFACE:softpath_warnings>)
target_compile_definitions(softpath_experiments PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SOFTPATH_VERSION="${PROJECT_VERSION}"
                           SOFTPATH_VIEWER_BUILD_DIR="${PROJECT_BINARY_DIR}/viewer")

# softpath-core is the program; softpath, the command users and tests call, is a launcher that
# needs only the C library, so that it blocks the stop signals before the core's many shared
# libraries load (launch.cpp).
add_executable(softpath-core main.cpp)
target_link_libraries(softpath-core PRIVATE softpath_experiments nlohmann_json::nlohmann_json CLI11::CLI11 softpath_warnings)
target_compile_definitions(softpath-core PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(softpath launch.cpp)
target_link_libraries(softpath PRIVATE softpath_warnings)
target_include_directories(softpath PRIVATE ${PROJECT_SOURCE_DIR})
# Static and never instrumented, in sanitizer builds too: neither a dynamic loader nor a sanitizer
# runtime (milliseconds of set-up) runs before its first instruction blocks the signals.
target_compile_options(softpath PRIVATE -fno-sanitize=all)
target_link_options(softpath PRIVATE -static -fno-sanitize=all)
add_dependencies(softpath softpath-core)
install(TARGETS softpath softpath-core RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
