# Benchmarks of the oscillation fitter: accuracy by Monte Carlo, and speed.
add_executable(bench_fit_monte_carlo fit_monte_carlo_bench.cpp)
gyrod_target_defaults(bench_fit_monte_carlo)
target_link_libraries(bench_fit_monte_carlo PRIVATE gyrod_core Threads::Threads)

# The counting allocator (tests/support) replaces its operator new: allocations per frame.
add_executable(bench_fit_speed fit_speed_bench.cpp)
gyrod_target_defaults(bench_fit_speed)
target_link_libraries(bench_fit_speed PRIVATE gyrod_core gyrod_counting_allocator)

# The tracking readings fit: w1K and the tracking mean against the truth.
add_executable(bench_readings_fit readings_fit_bench.cpp)
gyrod_target_defaults(bench_readings_fit)
target_link_libraries(bench_readings_fit PRIVATE gyrod_core)
