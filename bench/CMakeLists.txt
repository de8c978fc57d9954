# google benchmarks; results and the commands that made them live in docs/BENCHMARKS.md
function(pushtamp_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PUSHTAMP_SHARED_DIR="${PUSHTAMP_SHARED_DIR}")
endfunction()

pushtamp_add_bench(bench_robot SOURCES bench_robot.cpp LIBS pushtamp_robot)
pushtamp_add_bench(bench_sim SOURCES bench_sim.cpp LIBS pushtamp_sim)
