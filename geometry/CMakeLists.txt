file(GLOB SOFTPATH_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softpath_geometry STATIC ${SOFTPATH_GEOMETRY_SOURCES})
target_link_libraries(softpath_geometry PUBLIC softpath_core PRIVATE fcl CGAL::CGAL $<BUILD_INTERFACE:softpath_warnings>)
