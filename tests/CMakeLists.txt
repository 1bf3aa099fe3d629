# The test suite: GoogleTest binaries registered with ctest, one folder per area.

# gyrod_add_gtest(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# LABELS "threads" marks tests that exercise threads: scripts/run-tests also runs
# those under ThreadSanitizer.
function(gyrod_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  gyrod_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  # cmake/GyrodCompileOptions.cmake: test bodies compile cheaply unless they run numerics inline.
  if(GYROD_TEST_BODY_OPTIMIZATION AND NOT GYROD_TEST_BODIES_RUN_NUMERICS)
    target_compile_options(${name} PRIVATE ${GYROD_TEST_BODY_OPTIMIZATION})
  endif()
  if("threads" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY GYROD_THREADED_TESTS ${name})
  endif()
  # One ctest test per binary, not per test case: the binaries that write reference
  # images and videos load OpenCV's imgcodecs/videoio, ~250 shared libraries (~0.3 s a
  # start), which per test case would dominate the suite.
  # A failing binary prints GoogleTest's per-case report (--output-on-failure).
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  if(GYROD_SANITIZE MATCHES "thread")
    # Third-party suppressions only (see the file); the child processes a test starts
    # (the shipped gyrod) inherit them.
    set_tests_properties(${name} PROPERTIES ENVIRONMENT
      "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=${PROJECT_SOURCE_DIR}/tests/tsan-suppressions.txt")
  endif()
endfunction()

# Where tests find the build's own tools and the source tree's test data.
set(GYROD_TOOLS_DIR ${PROJECT_BINARY_DIR}/tools)
set(GYROD_SOURCE_DIR ${PROJECT_SOURCE_DIR})

# The support shared with the benches (tests/support, added by the top level).
gyrod_add_gtest(support_counting_allocator_test
  SOURCES support/counting_allocator_test.cpp
  LIBS gyrod_counting_allocator
  LABELS threads)

add_subdirectory(sim)
add_subdirectory(core)
add_subdirectory(codec)
add_subdirectory(capture)
add_subdirectory(config)
add_subdirectory(link)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(golden)

# The targets scripts/run-tests builds and runs under ThreadSanitizer.
get_property(threaded_tests GLOBAL PROPERTY GYROD_THREADED_TESTS)
add_custom_target(threaded_tests)
if(threaded_tests)
  add_dependencies(threaded_tests ${threaded_tests})
endif()
file(WRITE ${PROJECT_BINARY_DIR}/threaded_tests.txt "${threaded_tests}")

# Formatting is part of the suite: clang-format --dry-run on every C++ file.
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format)
if(CLANG_FORMAT)
  add_test(NAME lint.clang_format
    COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
  set_tests_properties(lint.clang_format PROPERTIES LABELS "lint;no_sanitizer")
endif()

# The man pages generated from the docs (cmake/GyrodManPages.cmake) render cleanly and
# cover the programs' options and the config's sections.
if(GYROD_BUILD_MAN)
  add_test(NAME docs.man_pages
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/man_pages_test.sh ${PROJECT_BINARY_DIR}/man $<TARGET_FILE:gyrod>
            $<TARGET_FILE:gyroctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.man_pages PROPERTIES LABELS "docs;no_sanitizer" SKIP_RETURN_CODE 77)
endif()
