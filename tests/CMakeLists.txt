# One GoogleTest executable per folder under tests/ (tests/planner -> planner_tests, ...),
# each case registered with ctest so that `ctest -j2` runs them in parallel.
find_package(GTest REQUIRED)
include(GoogleTest)

# tests/support: what every suite shares (process.h: the one way a test starts a process;
# time_scale.h: longer waits under the sanitizers).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)

# A case's ctest timeout, where a suite sets one: five times longer in a sanitizer tree, whose
# presets also set SOMAPLAN_TEST_TIME_SCALE for the waits inside the cases.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(SOMAPLAN_CASE_TIMEOUT 600)
else()
  set(SOMAPLAN_CASE_TIMEOUT 120)
endif()

file(GLOB SOMAPLAN_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SOMAPLAN_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
