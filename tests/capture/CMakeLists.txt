# tests for gyrod_capture
add_library(gyrod_capture_test_support STATIC capture_test_support.cpp)
gyrod_target_defaults(gyrod_capture_test_support)
target_link_libraries(gyrod_capture_test_support PUBLIC gyrod_capture GTest::gtest)

gyrod_add_gtest(capture_fake_device_test
  SOURCES fake_v4l2_device_test.cpp
  LIBS gyrod_capture_test_support
  LABELS threads)

gyrod_add_gtest(capture_test
  SOURCES capture_test.cpp
  LIBS gyrod_capture_test_support
  LABELS threads)

gyrod_add_gtest(capture_parts_test
  SOURCES capture_parts_test.cpp grey_decoder_test.cpp fake_controls_test.cpp thread_name_test.cpp first_camera_test.cpp
  LIBS gyrod_capture_test_support)

gyrod_add_gtest(capture_recording_test
  SOURCES recording_test.cpp image_sequence_replay_test.cpp grey_image_file_test.cpp tsan_suppressions.cpp
  LIBS gyrod_capture_test_support ext::opencv_imgcodecs ext::opencv_imgproc ext::opencv_videoio
  LABELS threads)

gyrod_add_gtest(capture_stress_test
  SOURCES stress_test.cpp
  LIBS gyrod_capture_test_support
  LABELS threads)

# The real backend on real hardware: opt-in, runs only with GYROD_HW_DEVICE set, else skipped (77).
add_executable(capture_v4l2_hardware_test v4l2_hardware_test.cpp)
gyrod_target_defaults(capture_v4l2_hardware_test)
target_link_libraries(capture_v4l2_hardware_test PRIVATE gyrod_capture GTest::gtest)
add_test(NAME capture.v4l2_hardware COMMAND capture_v4l2_hardware_test)
set_tests_properties(capture.v4l2_hardware PROPERTIES SKIP_RETURN_CODE 77 LABELS "hardware")
