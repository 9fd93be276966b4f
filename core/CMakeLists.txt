file(GLOB SOFTPATH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softpath_core STATIC ${SOFTPATH_CORE_SOURCES})
target_include_directories(softpath_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${SOFTPATH_INSTALL_INCLUDEDIR}>)
target_link_libraries(softpath_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:softpath_warnings>)
