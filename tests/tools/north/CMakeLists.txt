# tests of tools/gyroctl's north subcommand
gyrod_add_gtest(tools_north_test SOURCES north_input_json_test.cpp LIBS gyroctl_north)
target_compile_definitions(tools_north_test PRIVATE GYROD_SOURCE_DIR="${GYROD_SOURCE_DIR}")

add_test(NAME tools.gyroctl_north_cli
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gyroctl_north_cli_test.py
          $<TARGET_FILE:gyroctl> ${GYROD_SOURCE_DIR}/docs/examples)
set_tests_properties(tools.gyroctl_north_cli PROPERTIES LABELS "tools")
