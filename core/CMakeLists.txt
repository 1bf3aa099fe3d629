# gyrod_core: pure computation. No I/O, no threads, no clocks; depends on nothing of ours.
add_library(gyrod_core STATIC
  oscillation_model.cpp
  near_miss.cpp  # "did you mean" for the config's and gyroctl's unknown keys
)
gyrod_target_defaults(gyrod_core)
target_link_libraries(gyrod_core PUBLIC ext::opencv_core ext::opencv_imgproc Eigen3::Eigen)

add_subdirectory(readout)  # pointer readout
add_subdirectory(fit)      # oscillation fitter
add_subdirectory(north)    # calibration constants, north, azimuth
