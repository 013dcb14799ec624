# sim_tests: the VAL II interpreter and the simulated work cell (clients/adept_sim/val2, world):
# the planner's programs executed as motion, perturbed runs, the mutation table, `adept-sim run`.
# sim_slow_tests (ctest label "slow"): every shipped figure with a plan.
if(NOT TARGET somaplan_sim)
  return()  # clients/ not built
endif()
add_executable(sim_tests interpreter_test.cc figures_test.cc mutation_test.cc cli_test.cc bedlam_test.cc world_test.cc
                         perturb_test.cc)
target_link_libraries(sim_tests PRIVATE somaplan_sim somaplan_planner GTest::gtest_main)
add_dependencies(sim_tests adept-sim somaplan)
target_compile_definitions(sim_tests PRIVATE SOMAPLAN_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(sim_slow_tests all_figures_test.cc)
target_link_libraries(sim_slow_tests PRIVATE somaplan_sim somaplan_planner GTest::gtest_main)
gtest_discover_tests(sim_slow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS "slow")
