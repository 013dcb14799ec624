# somaplan_version: an interface target whose generated header <somaplan/version.h> states the
# version (project(VERSION)) and the git revision. Every binary links it for --version.
# The header is regenerated on every build (a new commit shows without reconfiguring);
# -DSOMAPLAN_GIT_REVISION=... fixes the revision (e.g. a package built from a tarball).
set(SOMAPLAN_GIT_REVISION "" CACHE STRING "git revision to report (default: git describe)")
set(SOMAPLAN_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/somaplan/version.h)
add_custom_target(somaplan_version_header
  COMMAND ${CMAKE_COMMAND} -DOUT=${SOMAPLAN_VERSION_HEADER} -DVERSION=${PROJECT_VERSION}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT_REVISION=${SOMAPLAN_GIT_REVISION}
          -P ${CMAKE_CURRENT_LIST_DIR}/write_version.cmake
  BYPRODUCTS ${SOMAPLAN_VERSION_HEADER}
  VERBATIM)
add_library(somaplan_version INTERFACE)
target_include_directories(somaplan_version INTERFACE ${PROJECT_BINARY_DIR}/generated)
add_dependencies(somaplan_version somaplan_version_header)
