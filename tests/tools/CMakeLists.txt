add_test(NAME tools.gyrosim_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gyrosim_cli_test.sh $<TARGET_FILE:gyrosim>)
set_tests_properties(tools.gyrosim_cli PROPERTIES LABELS "tools")
add_subdirectory(north)
add_subdirectory(gyroctl)
