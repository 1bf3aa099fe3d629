# tests of tools/gyroctl's socket subcommands (issue 7): the real gyroctl against the
# shipped gyrod on its simulator, and unit tests of what gyroctl prints.
add_test(NAME tools.gyroctl_cli
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gyroctl_cli_test.py
          $<TARGET_FILE:gyroctl> $<TARGET_FILE:gyrod>)
set_tests_properties(tools.gyroctl_cli PROPERTIES LABELS "tools" TIMEOUT 300)

gyrod_add_gtest(tools_gyroctl_text_test SOURCES gyroctl_text_test.cpp LIBS gyroctl_client)

# "did you mean" and the decimal-comma hint (issue 15), on a made-up command line.
gyrod_add_gtest(tools_gyroctl_usage_hints_test SOURCES usage_hints_test.cpp LIBS gyroctl_client)
add_test(NAME tools.gyroctl_version COMMAND gyroctl --version)
set_tests_properties(tools.gyroctl_version PROPERTIES LABELS "tools"
  PASS_REGULAR_EXPRESSION "^gyroctl ${PROJECT_VERSION} \\(protocol [0-9]+\\.[0-9]+\\)\n$")
