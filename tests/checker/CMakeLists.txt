file(GLOB CHECKER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(checker_tests ${CHECKER_TEST_SOURCES})
target_link_libraries(checker_tests PRIVATE somaplan_planner GTest::gtest_main)
# The tests reach the checker's private rule functions (check_rules.h) for the rules no whole
# plan can reach (see check.cc), and run the real CLI binary.
target_include_directories(checker_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
target_compile_definitions(checker_tests PRIVATE SOMAPLAN_DATA_DIR="${SOMAPLAN_DATA_DIR}"
  SOMAPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(checker_tests somaplan)
gtest_discover_tests(checker_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
