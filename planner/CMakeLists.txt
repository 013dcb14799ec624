# The planning library, one folder per stage of the source's pipeline (docs/architecture.md):
# core, geometry, input, plan, solve, assemble, check, val2. Each stage's public headers are
# include/somaplan/<stage>/, its sources and private headers src/<stage>/. Sources are globbed
# so that each unit is one .cc beside its header.
file(GLOB SOMAPLAN_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cc)
add_library(somaplan_planner STATIC ${SOMAPLAN_PLANNER_SOURCES})
target_include_directories(somaplan_planner
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(somaplan_planner PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(somaplan_planner PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME planner)
# The name find_package(somaplan) gives it, so a parent project's add_subdirectory agrees.
add_library(somaplan::planner ALIAS somaplan_planner)

# The command-line tool: one file per subcommand under cli/.
file(GLOB SOMAPLAN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(somaplan ${SOMAPLAN_CLI_SOURCES})
target_link_libraries(somaplan PRIVATE somaplan_planner CLI11::CLI11)
