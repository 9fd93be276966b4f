include(GNUInstallDirs)
file(GLOB SOFTPATH_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SOFTPATH_EXPERIMENTS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(softpath_experiments STATIC ${SOFTPATH_EXPERIMENTS_SOURCES})
target_link_libraries(softpath_experiments PUBLIC softpath_planning nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp softpath_warnings)
target_compile_definitions(softpath_experiments PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SOFTPATH_VERSION="${PROJECT_VERSION}"
                           SOFTPATH_VIEWER_BUILD_DIR="${PROJECT_BINARY_DIR}/viewer")

add_executable(softpath main.cpp)
target_link_libraries(softpath PRIVATE softpath_experiments CLI11::CLI11 softpath_warnings)
target_compile_definitions(softpath PRIVATE SOFTPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS softpath RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
