# Google Benchmark targets: each bench/*_bench.cc is one executable in build/bin.
find_package(benchmark REQUIRED)
file(GLOB SOMAPLAN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${SOMAPLAN_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE somaplan_planner benchmark::benchmark)
endforeach()
# sim_bench runs the simulated work cell (clients/adept_sim): only where clients/ is built.
if(TARGET somaplan_sim)
  target_link_libraries(sim_bench PRIVATE somaplan_sim)
else()
  set_target_properties(sim_bench PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
