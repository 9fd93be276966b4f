file(GLOB SOFTPATH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softpath_core STATIC ${SOFTPATH_CORE_SOURCES})
target_include_directories(softpath_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(softpath_core PUBLIC Eigen3::Eigen PRIVATE softpath_warnings)
