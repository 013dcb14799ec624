# A short libFuzzer run of both input parsers on every test run (tools/fuzz.sh; longer runs by
# hand with FUZZ_SECONDS). Needs clang with libFuzzer; without it the test is not registered.
find_program(SOMAPLAN_CLANGXX clang++)
if(SOMAPLAN_CLANGXX)
  add_test(NAME fuzz_parsers_smoke
           COMMAND sh ${PROJECT_SOURCE_DIR}/tools/fuzz.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_parsers_smoke PROPERTIES
    ENVIRONMENT "FUZZ_SECONDS=20;FUZZ_BUILD=${PROJECT_BINARY_DIR}/fuzz;CXX_FUZZ=${SOMAPLAN_CLANGXX}"
    TIMEOUT 900 LABELS "slow;fuzz")
else()
  message(STATUS "clang++ not found: the fuzz smoke test is not registered")
endif()
