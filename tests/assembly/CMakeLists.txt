file(GLOB ASSEMBLY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(assembly_tests ${ASSEMBLY_TEST_SOURCES})
target_link_libraries(assembly_tests PRIVATE somaplan_planner GTest::gtest_main)
# The tests reach the planner's private headers (regrasp.h, ordering.h, pads.h) to test stages.
target_include_directories(assembly_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
target_compile_definitions(assembly_tests PRIVATE SOMAPLAN_DATA_DIR="${SOMAPLAN_DATA_DIR}"
  SOMAPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
gtest_discover_tests(assembly_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
