# Readout benchmarks (issue 3): accuracy against the simulator's truth, and speed.
add_library(gyrod_bench_readout STATIC paper_baseline.cpp sim_scene_truth.cpp)
gyrod_target_defaults(gyrod_bench_readout)
target_link_libraries(gyrod_bench_readout PUBLIC gyrod_core gyrod_sim ext::opencv_imgproc Eigen3::Eigen)

add_executable(bench_readout_accuracy readout_accuracy_bench.cpp)
gyrod_target_defaults(bench_readout_accuracy)
target_link_libraries(bench_readout_accuracy PRIVATE gyrod_bench_readout)

add_executable(bench_readout_speed readout_speed_bench.cpp)
gyrod_target_defaults(bench_readout_speed)
target_link_libraries(bench_readout_speed PRIVATE gyrod_bench_readout)
