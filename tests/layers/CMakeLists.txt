# layers_tests: the include graph, read from the source tree, runs one way (docs/architecture.md).
add_executable(layers_tests layers_test.cc)
target_link_libraries(layers_tests PRIVATE GTest::gtest_main)
target_compile_definitions(layers_tests PRIVATE SOMAPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(layers_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
