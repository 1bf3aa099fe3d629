# Benchmarks print their figures next to their targets; scripts/run-bench runs them all.
# Each area has its own folder; executables are named bench_<area>_<what>.
add_subdirectory(sim)
add_subdirectory(readout)
add_subdirectory(fit)
add_subdirectory(capture)
add_subdirectory(daemon)
add_subdirectory(trust)
add_subdirectory(link)
