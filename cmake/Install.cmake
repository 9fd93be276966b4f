# softpath as a library (docs/library.md): `cmake --install` puts the layer libraries, their
# public headers and a CMake package into the prefix, so that another project can write
#   find_package(softpath REQUIRED)
#   target_link_libraries(app PRIVATE softpath::softpath)
# The layers are static libraries; their private dependencies (FCL, CGAL, SUNDIALS, NLopt, OMPL,
# CHOLMOD, yaml-cpp, Assimp) are linked into the consumer, so softpathConfig.cmake finds them
# again, but none of their headers is included by an installed header.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SOFTPATH_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/softpath)

# The umbrella target softpath::softpath: every layer, the experiment runner on top.
add_library(softpath_library INTERFACE)
target_link_libraries(softpath_library INTERFACE softpath_experiments)
set_target_properties(softpath_library PROPERTIES EXPORT_NAME softpath)
add_library(softpath::softpath ALIAS softpath_library)
foreach(layer core geometry solvers planning experiments)
  set_target_properties(softpath_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(softpath::${layer} ALIAS softpath_${layer})
endforeach()

install(TARGETS softpath_core softpath_geometry softpath_solvers softpath_planning
                softpath_experiments softpath_library softpath_cholmod softpath_ompl
        EXPORT softpathTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT softpathTargets NAMESPACE softpath:: DESTINATION ${SOFTPATH_CMAKE_INSTALL_DIR})

# Public headers: every header of core, geometry, solvers and planning, and the experiments
# headers a program calls to load and run a config. The rest of experiments/ (the CLI's output
# writer, viewer, sweep internals, the JSON forms) is the program's own and uses nlohmann.
foreach(layer core geometry solvers planning)
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${layer}/*.h)
  install(FILES ${headers} DESTINATION ${SOFTPATH_INSTALL_INCLUDEDIR}/${layer})
endforeach()
set(SOFTPATH_PUBLIC_EXPERIMENTS_HEADERS ConfigLoader.h ConfigReference.h Experiment.h Scene.h Sweep.h)
list(TRANSFORM SOFTPATH_PUBLIC_EXPERIMENTS_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/experiments/)
install(FILES ${SOFTPATH_PUBLIC_EXPERIMENTS_HEADERS} DESTINATION ${SOFTPATH_INSTALL_INCLUDEDIR}/experiments)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/softpathConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/softpathConfig.cmake
                              INSTALL_DESTINATION ${SOFTPATH_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/softpathConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/softpathConfig.cmake ${PROJECT_BINARY_DIR}/softpathConfigVersion.cmake
        DESTINATION ${SOFTPATH_CMAKE_INSTALL_DIR})
