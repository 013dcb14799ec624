# tidy_clean: tools/tidy.sh over the whole tree against this build's compile_commands.json
# (.clang-tidy's curated checks; any finding fails). Skipped where clang-tidy is not installed,
# and not registered in the sanitizer trees, which compile only some suites.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  return()
endif()
add_test(NAME tidy_clean COMMAND bash ${PROJECT_SOURCE_DIR}/tools/tidy.sh)
set_tests_properties(tidy_clean PROPERTIES
  ENVIRONMENT "TIDY_BUILD_DIR=${PROJECT_BINARY_DIR};TIDY_LOG=${CMAKE_CURRENT_BINARY_DIR}/tidy.log"
  SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 3600 LABELS "slow;lint")
