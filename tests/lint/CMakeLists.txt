# tidy_clean: tools/tidy.sh over the whole tree against this build's compile_commands.json
# (.clang-tidy's curated checks; any finding fails). Skipped where clang-tidy is not installed,
# and not registered in the sanitizer trees, which compile only some suites.
#
# Registered only with -DSOMAPLAN_TIDY_TEST=ON: at about 14 CPU-s a file it takes some 17 minutes
# on two cores, which CI's 90 minutes cannot also hold, and the tests' and clients' files have
# not all had their first clean pass yet (issue 16).
option(SOMAPLAN_TIDY_TEST "register the tidy_clean ctest (about 17 minutes on 2 cores)" OFF)
if(NOT SOMAPLAN_TIDY_TEST OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  return()
endif()
add_test(NAME tidy_clean COMMAND bash ${PROJECT_SOURCE_DIR}/tools/tidy.sh)
set_tests_properties(tidy_clean PROPERTIES
  ENVIRONMENT "TIDY_BUILD_DIR=${PROJECT_BINARY_DIR};TIDY_LOG=${CMAKE_CURRENT_BINARY_DIR}/tidy.log"
  SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 3600 LABELS "slow;lint")
