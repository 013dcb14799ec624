# The lab dashboard: built with npm (vite) into ${CMAKE_BINARY_DIR}/dashboard, which the daemon
# serves at / by default (<dir of executable>/../dashboard). Part of ALL, so `cmake --build`
# builds it.
#
# The dashboard is part of the product: a build that cannot make it fails at configure time,
# naming what is missing, unless the builder says -DSOMAPLAN_BUILD_DASHBOARD=OFF (then the daemon
# serves a notice page at /). The tools are pinned in package.json / package-lock.json to
# versions that run on Debian bookworm's own nodejs 18 and npm 9: vite 6.4 (node ^18 || ^20 ||
# >=22), playwright-core 1.61 (node >= 18). The check below is the same range; raise both together.
#
# The npm work happens in a stage directory inside the build tree (node_modules included), so
# the source tree stays clean and several build directories never fight over one node_modules.
option(SOMAPLAN_BUILD_DASHBOARD "Build the web dashboard with npm (OFF: the daemon serves a notice)" ON)
if(NOT SOMAPLAN_BUILD_DASHBOARD)
  message(STATUS "dashboard: SOMAPLAN_BUILD_DASHBOARD is OFF; not built")
  return()
endif()

set(_dashboard_off "or configure with -DSOMAPLAN_BUILD_DASHBOARD=OFF to build without the dashboard")
find_program(SOMAPLAN_NODE node)
find_program(SOMAPLAN_NPM npm)
if(NOT SOMAPLAN_NODE OR NOT SOMAPLAN_NPM)
  message(FATAL_ERROR "dashboard: node or npm not found (node: ${SOMAPLAN_NODE}, npm: ${SOMAPLAN_NPM}). "
                      "Install them (Debian: apt-get install nodejs npm; tools/install-deps.sh does), "
                      "${_dashboard_off}.")
endif()
execute_process(COMMAND ${SOMAPLAN_NODE} --version OUTPUT_VARIABLE _node_version
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _node_rc)
string(REGEX REPLACE "^v" "" _node_version "${_node_version}")
# vite 6's engines: ^18.0.0 || ^20.0.0 || >=22.0.0 (node 19 and 21 are not supported).
if(NOT _node_rc EQUAL 0 OR _node_version VERSION_LESS 18.0 OR
   (_node_version VERSION_GREATER_EQUAL 19.0 AND _node_version VERSION_LESS 20.0) OR
   (_node_version VERSION_GREATER_EQUAL 21.0 AND _node_version VERSION_LESS 22.0))
  message(FATAL_ERROR "dashboard: ${SOMAPLAN_NODE} is node '${_node_version}'; the pinned vite 6 needs "
                      "node 18, 20 or >= 22 (Debian bookworm's nodejs 18 will do), ${_dashboard_off}.")
endif()
message(STATUS "dashboard: node ${_node_version} (${SOMAPLAN_NODE}), npm ${SOMAPLAN_NPM}")

set(DASHBOARD_SRC ${CMAKE_CURRENT_SOURCE_DIR})
set(DASHBOARD_STAGE ${CMAKE_BINARY_DIR}/dashboard-stage)
set(DASHBOARD_OUT ${CMAKE_BINARY_DIR}/dashboard)
set(SOMAPLAN_DASHBOARD_NODE_MODULES ${DASHBOARD_STAGE}/node_modules CACHE INTERNAL
    "node_modules of the dashboard build (playwright-core for the browser tests)")
set(SOMAPLAN_DASHBOARD_OUT ${DASHBOARD_OUT} CACHE INTERNAL "The built dashboard")

# Dependencies exactly as locked (npm ci); npm install only when there is no lock file.
if(EXISTS ${DASHBOARD_SRC}/package-lock.json)
  set(_npm_install ci)
  set(_npm_inputs ${DASHBOARD_SRC}/package.json ${DASHBOARD_SRC}/package-lock.json)
else()
  set(_npm_install install)
  set(_npm_inputs ${DASHBOARD_SRC}/package.json)
endif()
add_custom_command(
  OUTPUT ${DASHBOARD_STAGE}/node_modules/.somaplan-installed
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DASHBOARD_STAGE}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_npm_inputs} ${DASHBOARD_STAGE}
  COMMAND ${CMAKE_COMMAND} -E chdir ${DASHBOARD_STAGE}
          ${SOMAPLAN_NPM} ${_npm_install} --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${DASHBOARD_STAGE}/node_modules/.somaplan-installed
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  DEPENDS ${_npm_inputs}
  COMMENT "dashboard: npm ${_npm_install}"
  VERBATIM)

file(GLOB_RECURSE DASHBOARD_SOURCES CONFIGURE_DEPENDS ${DASHBOARD_SRC}/src/*)
set(DASHBOARD_TOP ${DASHBOARD_SRC}/index.html ${DASHBOARD_SRC}/vite.config.js
                  ${DASHBOARD_SRC}/compress.mjs)
add_custom_command(
  OUTPUT ${DASHBOARD_OUT}/index.html
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${DASHBOARD_STAGE}/src
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${DASHBOARD_SRC}/src ${DASHBOARD_STAGE}/src
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${DASHBOARD_TOP} ${DASHBOARD_STAGE}
  COMMAND ${CMAKE_COMMAND} -E chdir ${DASHBOARD_STAGE}
          ${CMAKE_COMMAND} -E env SOMAPLAN_DASHBOARD_OUT=${DASHBOARD_OUT}
          ${SOMAPLAN_NPM} run build --silent -- --logLevel warn
  DEPENDS ${DASHBOARD_SOURCES} ${DASHBOARD_TOP} ${DASHBOARD_STAGE}/node_modules/.somaplan-installed
  COMMENT "dashboard: vite build into ${DASHBOARD_OUT}"
  VERBATIM)
# The figure library beside the page (see write_figures.cmake); written again after every vite
# build (which empties the folder) and whenever the CLI changes, without rebuilding the page.
add_custom_command(
  OUTPUT ${DASHBOARD_OUT}/figures.json
  COMMAND ${CMAKE_COMMAND} -DSOMAPLAN=$<TARGET_FILE:somaplan> -DOUT=${DASHBOARD_OUT}/figures.json
          -P ${DASHBOARD_SRC}/write_figures.cmake
  DEPENDS ${DASHBOARD_OUT}/index.html ${DASHBOARD_SRC}/write_figures.cmake somaplan
  COMMENT "dashboard: figures.json from somaplan figures --json"
  VERBATIM)
add_custom_target(dashboard ALL DEPENDS ${DASHBOARD_OUT}/index.html ${DASHBOARD_OUT}/figures.json)
