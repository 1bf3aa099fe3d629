# Benchmarks for the daemon: publish cost, fan-out, latency, allocations.
# The counting allocator (tests/support) replaces its operator new: allocations per op.
add_executable(bench_daemon_publish publish_bench.cpp)
gyrod_target_defaults(bench_daemon_publish)
target_link_libraries(bench_daemon_publish PRIVATE gyrod_daemon gyrod_counting_allocator benchmark::benchmark)

# End to end (the daemon's targets): the shipped gyrod as a child process, or the daemon's
# classes in-process, on native recordings of simulated measurements; RECORD's cost and drops (record).
add_library(gyrod_daemon_bench_support STATIC daemon_bench_support.cpp)
gyrod_target_defaults(gyrod_daemon_bench_support)
target_link_libraries(gyrod_daemon_bench_support PUBLIC gyrod_daemon gyrod_capture gyrod_sim)
target_compile_definitions(gyrod_daemon_bench_support PRIVATE GYROD_BIN="$<TARGET_FILE:gyrod>")

foreach(bench capture_to_socket_latency replay_max live_cpu long_run_rss record)
  add_executable(bench_daemon_${bench} ${bench}_bench.cpp)
  gyrod_target_defaults(bench_daemon_${bench})
  target_link_libraries(bench_daemon_${bench} PRIVATE gyrod_daemon_bench_support)
  add_dependencies(bench_daemon_${bench} gyrod)
endforeach()
