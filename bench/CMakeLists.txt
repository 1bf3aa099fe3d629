# Benchmarks print the figures the issues ask for; run them with scripts/run-bench.
add_executable(bench_sim_render sim_render_bench.cpp)
gyrod_target_defaults(bench_sim_render)
target_link_libraries(bench_sim_render PRIVATE gyrod_sim benchmark::benchmark benchmark::benchmark_main)
