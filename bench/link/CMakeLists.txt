# Benchmarks for the total-station link: faults, reconnects, latency, alpha_s.
add_executable(bench_link_faults link_faults_bench.cpp)
gyrod_target_defaults(bench_link_faults)
target_link_libraries(bench_link_faults PRIVATE gyrod_link)

# Automatic tracking in closed loop (the link's stretch goal): the physical gyro, the
# tracking controller, a GeoCOM latency model and the motorised alidade.
add_executable(bench_auto_tracking bench_auto_tracking.cpp)
gyrod_target_defaults(bench_auto_tracking)
target_link_libraries(bench_auto_tracking PRIVATE gyrod_link gyrod_sim gyrod_bench_readout)
