# `import softpath` (docs/python.md): the pybind11 extension _softpath over the experiments layer,
# and the pure-Python package around it, laid out in ${PROJECT_BINARY_DIR}/python/softpath so
# that PYTHONPATH=build/python imports it from the build tree; `cmake --install` puts the same
# package into SOFTPATH_PYTHON_INSTALL_DIR. pybind11 stays in this folder.
set(SOFTPATH_PYTHON_AVAILABLE OFF PARENT_SCOPE)
if(NOT SOFTPATH_PYTHON)
  message(STATUS "softpath Python module: off (SOFTPATH_PYTHON=OFF)")
  return()
endif()
if(SOFTPATH_SANITIZE)
  # The interpreter is not instrumented: the module would need ASan's runtime preloaded into it.
  message(STATUS "softpath Python module: not built in a sanitizer build (SOFTPATH_SANITIZE=ON)")
  return()
endif()
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # the interpreter with numpy and matplotlib
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "softpath Python module: not built, pybind11 or the Python headers are missing "
                 "(apt-get install pybind11-dev python3-dev, or bash scripts/install-deps.sh)")
  return()
endif()
message(STATUS "softpath Python module: ${Python_EXECUTABLE} ${Python_VERSION}, pybind11 ${pybind11_VERSION}")
set(SOFTPATH_PYTHON_AVAILABLE ON PARENT_SCOPE)
set(SOFTPATH_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

set(package_dir ${PROJECT_BINARY_DIR}/python/softpath)
pybind11_add_module(_softpath module.cpp)
target_link_libraries(_softpath PRIVATE softpath_experiments nlohmann_json::nlohmann_json softpath_warnings)
set_target_properties(_softpath PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/softpath/*.py)
set(copied)
foreach(source ${python_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
                     DEPENDS ${source} VERBATIM)
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(softpath_python ALL DEPENDS ${copied})
add_dependencies(_softpath softpath_python)

include(GNUInstallDirs)
set(SOFTPATH_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE PATH
    "Where cmake --install puts the softpath Python package (relative to the prefix)")
install(TARGETS _softpath LIBRARY DESTINATION ${SOFTPATH_PYTHON_INSTALL_DIR}/softpath)
install(FILES ${python_sources} DESTINATION ${SOFTPATH_PYTHON_INSTALL_DIR}/softpath)
