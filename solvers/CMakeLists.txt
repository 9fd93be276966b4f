file(GLOB SOFTPATH_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softpath_solvers STATIC ${SOFTPATH_SOLVERS_SOURCES})
target_link_libraries(softpath_solvers PUBLIC softpath_geometry PRIVATE softpath_cholmod NLopt::nlopt $<BUILD_INTERFACE:softpath_warnings>
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
