# The viewer behind `softpath view` and `softpath figures` (docs/viewer.md): three.js and the
# page's script bundled by esbuild into ${CMAKE_CURRENT_BINARY_DIR}/softpath-viewer.js, one classic
# script that `softpath view` inlines into viewer.html. npm ci installs the pinned packages of
# package-lock.json into this build directory (never into the source tree); nothing is fetched
# when a page runs. --prefer-offline: packages already in npm's cache (~/.npm) are taken from
# there without asking the registry, so a second build tree or a rebuild needs no network.
find_program(SOFTPATH_NODE NAMES node nodejs)
find_program(SOFTPATH_NPM npm)
set(SOFTPATH_VIEWER_AVAILABLE OFF PARENT_SCOPE)
if(NOT SOFTPATH_NODE OR NOT SOFTPATH_NPM)
  message(WARNING "softpath viewer: node or npm not found, so the viewer bundle is not built. "
                  "Install nodejs npm: apt-get install nodejs npm (or bash scripts/install-deps.sh), then "
                  "reconfigure; softpath view and softpath figures will be unavailable (they exit 2 saying so).")
  return()
endif()
set(SOFTPATH_VIEWER_AVAILABLE ON PARENT_SCOPE)
execute_process(COMMAND ${SOFTPATH_NODE} --version OUTPUT_VARIABLE softpath_node_version OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX MATCH "^v([0-9]+)" softpath_node_major "${softpath_node_version}")
if(CMAKE_MATCH_1 AND CMAKE_MATCH_1 LESS 20)
  message(WARNING "softpath viewer: Node.js ${softpath_node_version} builds the bundle, but playwright-core "
                  "(softpath figures, the browser tests) needs Node.js 20 or later.")
endif()

set(out ${CMAKE_CURRENT_BINARY_DIR})
set(stamp ${out}/node_modules/.package-lock.json)  # npm ci writes it last
add_custom_command(
  OUTPUT ${stamp}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${out}
  COMMAND ${SOFTPATH_NPM} ci --prefer-offline --no-audit --no-fund --ignore-scripts --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
  WORKING_DIRECTORY ${out}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: three.js, esbuild, playwright-core, pngjs at the versions of viewer/package-lock.json"
  VERBATIM)

file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
add_custom_command(
  OUTPUT ${out}/softpath-viewer.js
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${out}/node_modules
          ${SOFTPATH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.cjs ${out}/softpath-viewer.js
  DEPENDS ${stamp} ${viewer_sources} ${CMAKE_CURRENT_SOURCE_DIR}/build.cjs
  COMMENT "esbuild: viewer/src -> softpath-viewer.js"
  VERBATIM)
# The figures script and its Chromium launcher run from beside node_modules.
add_custom_command(
  OUTPUT ${out}/figures.cjs ${out}/chromium.cjs
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/figures.cjs ${CMAKE_CURRENT_SOURCE_DIR}/chromium.cjs ${out}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figures.cjs ${CMAKE_CURRENT_SOURCE_DIR}/chromium.cjs
  VERBATIM)
add_custom_target(softpath_viewer ALL DEPENDS ${out}/softpath-viewer.js ${out}/figures.cjs ${out}/chromium.cjs)
# `cmake --build build --target softpath` builds the bundle too: the binary finds it here.
add_dependencies(softpath softpath_viewer)

include(GNUInstallDirs)
install(FILES ${out}/softpath-viewer.js ${out}/figures.cjs ${out}/chromium.cjs DESTINATION ${CMAKE_INSTALL_DATADIR}/softpath)
install(DIRECTORY ${out}/node_modules/playwright-core DESTINATION ${CMAKE_INSTALL_DATADIR}/softpath/node_modules)
