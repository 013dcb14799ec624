file(GLOB ADVISE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(advise_tests ${ADVISE_TEST_SOURCES})
target_link_libraries(advise_tests PRIVATE somaplan_planner GTest::gtest_main)
# The brute force reaches the advice's pose tables (advise/pose_reach.h) to list the poses.
target_include_directories(advise_tests PRIVATE ${CMAKE_SOURCE_DIR}/planner/src)
target_compile_definitions(advise_tests PRIVATE SOMAPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
gtest_discover_tests(advise_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
