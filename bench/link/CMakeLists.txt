# Benchmarks for the total-station link (issue 17): faults, reconnects, latency, alpha_s.
add_executable(bench_link_faults link_faults_bench.cpp)
gyrod_target_defaults(bench_link_faults)
target_link_libraries(bench_link_faults PRIVATE gyrod_link)
