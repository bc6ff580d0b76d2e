# Speed goals as Google Benchmark programs (never timed assertions in tests).
if(NOT FA_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(fa_bench_plan plan_bench.cpp)
target_link_libraries(fa_bench_plan PRIVATE followahead_planner followahead_io followahead_sim benchmark::benchmark)
target_compile_definitions(fa_bench_plan PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}")

# The server's work around a plan (decode, schema, answer writer), without HTTP.
if(TARGET followahead_server)
  add_executable(fa_bench_answer answer_bench.cpp)
  target_link_libraries(fa_bench_answer PRIVATE followahead_server followahead_io benchmark::benchmark)
  target_compile_definitions(fa_bench_answer PRIVATE FA_SOURCE_DIR="${FA_SOURCE_DIR}")
endif()
