# clients_tests: the controller link, the simulated controller, and the whole chain over real
# ptys, sockets and processes (adept-sim, somaplan-client, somaplan, somaplan-daemon).
if(NOT TARGET somaplan_link OR NOT TARGET somaplan_adept_sim)
  return()  # clients/ not built (SOMAPLAN_BUILD_SERVER=OFF)
endif()
file(GLOB CLIENTS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(clients_tests ${CLIENTS_TEST_SOURCES})
target_link_libraries(clients_tests PRIVATE somaplan_adept_sim somaplan_link somaplan_fetch
                                            GTest::gtest_main)
target_include_directories(clients_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(clients_tests somaplan-client adept-sim somaplan)
# The daemon end-to-end tests run when the daemon is part of this build; otherwise they are
# compiled and report themselves skipped.
if(TARGET somaplan-daemon)
  add_dependencies(clients_tests somaplan-daemon)
  set(CLIENTS_HAVE_DAEMON 1)
else()
  set(CLIENTS_HAVE_DAEMON 0)
endif()
target_compile_definitions(clients_tests PRIVATE
  SOMAPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SOMAPLAN_HAVE_DAEMON=${CLIENTS_HAVE_DAEMON})
gtest_discover_tests(clients_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SOMAPLAN_CASE_TIMEOUT})
