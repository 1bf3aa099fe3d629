# Benchmarks for the daemon (issue 7): publish cost, fan-out, latency, allocations.
add_executable(bench_daemon_publish publish_bench.cpp counting_allocator.cpp)
gyrod_target_defaults(bench_daemon_publish)
target_link_libraries(bench_daemon_publish PRIVATE gyrod_daemon benchmark::benchmark)
