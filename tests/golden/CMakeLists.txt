# The golden replay corpus (README.md here): the built gyrod on frozen inputs, its NDJSON
# output compared with the reviewed expected output by golden.py (no C++ to compile).
find_program(GYROD_PYTHON3 NAMES python3)
if(GYROD_PYTHON3)
  add_test(NAME golden.replay
    COMMAND ${GYROD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/golden.py check $<TARGET_FILE:gyrod>)
  set_tests_properties(golden.replay PROPERTIES LABELS "golden;daemon" TIMEOUT 300)
else()
  message(STATUS "python3 not found: the golden replay test (golden.replay) is not registered")
endif()
