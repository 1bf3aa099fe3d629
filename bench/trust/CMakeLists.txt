# The trust targets on simulated field scenes (camera step and drift, distortion and an
# eyepiece, JPEG, graduation error, pointer shapes): gyrod's readout and fit as the
# daemon chains them, configured as a surveyor would.
add_executable(bench_trust_scenes bench_trust_scenes.cpp)
gyrod_target_defaults(bench_trust_scenes)
target_link_libraries(bench_trust_scenes PRIVATE gyrod_daemon gyrod_sim Threads::Threads)
