# Read by ctest after the discovered planner_tests: the long counts carry the label `slow`, so
# that `ctest -LE slow` is the quick loop (tools/test.sh runs them, with SOMAPLAN_SLOW_TESTS=1).
foreach(test FigureCounts.EveryPublishedCountMatchesTheSolver FigureCounts.BedlamDistinctSolutions)
  list(FIND planner_tests_TESTS ${test} found)  # (not IN_LIST: ctest sets no policies)
  if(NOT found EQUAL -1)
    set_tests_properties(${test} PROPERTIES LABELS slow)
  endif()
endforeach()
