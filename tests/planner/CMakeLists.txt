file(GLOB PLANNER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(planner_tests ${PLANNER_TEST_SOURCES})
target_link_libraries(planner_tests PRIVATE somaplan_planner GTest::gtest_main)
target_compile_definitions(planner_tests PRIVATE SOMAPLAN_DATA_DIR="${SOMAPLAN_DATA_DIR}"
  SOMAPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
gtest_discover_tests(planner_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/slow_labels.cmake)
