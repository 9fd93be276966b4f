file(GLOB SOFTPATH_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softpath_planning STATIC ${SOFTPATH_PLANNING_SOURCES})
target_link_libraries(softpath_planning PUBLIC softpath_solvers PRIVATE softpath_ompl $<BUILD_INTERFACE:softpath_warnings>)
