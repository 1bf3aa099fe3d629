# tests of tools/gyroctl's socket subcommands (issue 7): the real gyroctl against the
# shipped gyrod on its simulator, and unit tests of what gyroctl prints.
add_test(NAME tools.gyroctl_cli
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gyroctl_cli_test.py
          $<TARGET_FILE:gyroctl> $<TARGET_FILE:gyrod>)
set_tests_properties(tools.gyroctl_cli PROPERTIES LABELS "tools" TIMEOUT 300)

gyrod_add_gtest(tools_gyroctl_text_test SOURCES gyroctl_text_test.cpp LIBS gyroctl_client)

# gyroctl evaluate (issue 12): each recording format through the pipeline, the set file.
gyrod_add_gtest(tools_gyroctl_evaluate_test SOURCES evaluate_test.cpp
  LIBS gyroctl_client gyrod_sim ext::opencv_imgproc ext::opencv_videoio
  LABELS threads)

# A simulated set-up end to end (issue 12): gyrosim --set-up -> gyroctl evaluate -> north,
# and the same live through gyrod's socket; every constant and W within 3 sigma of the truth.
add_test(NAME tools.set_up_e2e
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/set_up_e2e_test.py
          $<TARGET_FILE:gyrosim> $<TARGET_FILE:gyroctl> $<TARGET_FILE:gyrod>)
set_tests_properties(tools.set_up_e2e PROPERTIES LABELS "tools" TIMEOUT 300)
