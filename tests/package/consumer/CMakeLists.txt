# Another project using the planning library: configured by tests/package/install_test.sh
# against an installed somaplan (find_package) or, with -DSOMAPLAN_SOURCE=DIR, a source tree
# (add_subdirectory). Either way it links somaplan::planner.
cmake_minimum_required(VERSION 3.25)
project(somaplan_consumer LANGUAGES CXX)
if(SOMAPLAN_SOURCE)
  set(SOMAPLAN_BUILD_SERVER OFF)
  add_subdirectory(${SOMAPLAN_SOURCE} somaplan)
else()
  find_package(somaplan 0.1 REQUIRED)
endif()
add_executable(count_cube count_cube.cc)
target_link_libraries(count_cube PRIVATE somaplan::planner)
set_target_properties(count_cube PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
