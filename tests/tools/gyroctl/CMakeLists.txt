# tests of tools/gyroctl's socket subcommands: the real gyroctl against the
# shipped gyrod on its simulator, and unit tests of what gyroctl prints.
add_test(NAME tools.gyroctl_cli
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gyroctl_cli_test.py
          $<TARGET_FILE:gyroctl> $<TARGET_FILE:gyrod>)
set_tests_properties(tools.gyroctl_cli PROPERTIES LABELS "tools" TIMEOUT 300)

gyrod_add_gtest(tools_gyroctl_text_test SOURCES gyroctl_text_test.cpp LIBS gyroctl_client)

# gyroctl evaluate: each recording format through the pipeline, the set file.
gyrod_add_gtest(tools_gyroctl_evaluate_test SOURCES evaluate_test.cpp
  LIBS gyroctl_client gyrod_sim ext::opencv_imgproc ext::opencv_videoio
  LABELS threads)

# A simulated set-up end to end: gyrosim --set-up -> gyroctl evaluate -> north,
# and the same live through gyrod's socket; every constant and W within 3 sigma of the truth.
add_test(NAME tools.set_up_e2e
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/set_up_e2e_test.py
          $<TARGET_FILE:gyrosim> $<TARGET_FILE:gyroctl> $<TARGET_FILE:gyrod>)
set_tests_properties(tools.set_up_e2e PROPERTIES LABELS "tools" TIMEOUT 300)

# gyroctl report: journals read back, the refit, every plot kind drawing into
# its area, the pages' numbers, the PDF/SVG/PNG outputs of a measurement and of a set.
gyrod_add_gtest(tools_gyroctl_report_test SOURCES report_test.cpp LIBS gyroctl_report)
target_compile_definitions(tools_gyroctl_report_test PRIVATE GYROD_SOURCE_DIR="${GYROD_SOURCE_DIR}")

# gyroctl report, watch --json and wait-converged against the shipped gyrod.
add_test(NAME tools.gyroctl_report
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gyroctl_report_test.py
          $<TARGET_FILE:gyroctl> $<TARGET_FILE:gyrod> ${GYROD_SOURCE_DIR})
set_tests_properties(tools.gyroctl_report PROPERTIES LABELS "tools" TIMEOUT 300)

# "did you mean" and the decimal-comma hint, on a made-up command line.
gyrod_add_gtest(tools_gyroctl_usage_hints_test SOURCES usage_hints_test.cpp LIBS gyroctl_client)
add_test(NAME tools.gyroctl_version COMMAND gyroctl --version)
set_tests_properties(tools.gyroctl_version PROPERTIES LABELS "tools"
  PASS_REGULAR_EXPRESSION "^gyroctl ${PROJECT_VERSION} \\(protocol [0-9]+\\.[0-9]+\\)\n$")
