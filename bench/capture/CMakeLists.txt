# benchmarks for capture: each prints its figures next to the capture targets.
add_library(gyrod_capture_bench_support STATIC bench_support.cpp)
gyrod_target_defaults(gyrod_capture_bench_support)
target_link_libraries(gyrod_capture_bench_support PUBLIC gyrod_capture gyrod_sim)

foreach(bench cpu mjpeg_decode replay)
  add_executable(bench_capture_${bench} ${bench}_bench.cpp)
  gyrod_target_defaults(bench_capture_${bench})
  target_link_libraries(bench_capture_${bench} PRIVATE gyrod_capture_bench_support)
endforeach()
target_link_libraries(bench_capture_mjpeg_decode PRIVATE PkgConfig::TURBOJPEG)
