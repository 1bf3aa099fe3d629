# Warnings, sanitizers and the helper every gyrod target uses.
# -Wnull-dereference is a flow analysis that depends on inlining: under the sanitizers'
# instrumentation GCC 12 reports paths inside libstdc++ and CLI11 that cannot happen.
# Unsanitized builds keep it; sanitized ones check at run time (UBSan). Decided here, not
# in a generator expression: GYROD_SANITIZE=address,undefined holds a comma, which would
# split $<BOOL:...> into two arguments and fail the configuration.
if(GYROD_SANITIZE)
  set(GYROD_NULL_DEREFERENCE_WARNING "")
else()
  set(GYROD_NULL_DEREFERENCE_WARNING -Wnull-dereference)
endif()
add_library(gyrod_compile_options INTERFACE)
target_compile_options(gyrod_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wfloat-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  ${GYROD_NULL_DEREFERENCE_WARNING}
  $<$<BOOL:${GYROD_WERROR}>:-Werror>)
target_include_directories(gyrod_compile_options INTERFACE ${PROJECT_SOURCE_DIR})

if(GYROD_SANITIZE)
  message(STATUS "gyrod: building with -fsanitize=${GYROD_SANITIZE}")
  # -O1 as the sanitizers' documentation recommends; -g1 keeps the line tables their
  # reports need. Both after the build type's flags, so they win: -O2 -g made every
  # sanitized translation unit ~1.6x as expensive to compile for no better report.
  add_compile_options(-fsanitize=${GYROD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -O1 -g1)
  add_link_options(-fsanitize=${GYROD_SANITIZE})
  add_compile_definitions(GYROD_SANITIZED=1)
endif()

if(GYROD_FUZZ)
  # Coverage feedback for libFuzzer in every library the harnesses reach; the harness
  # executables add -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GYROD_FUZZ needs clang (CC=clang-14 CXX=clang++-14); scripts/run-fuzz sets it up")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The optimisation level of code that only steers: test bodies, command-line glue.
# Compile time, not run time, is CI's cost: a GoogleTest file with CLI11 takes 25 s at
# -O1 under ASan+UBSan and 10 s at -O0, 16 s at -O3 and 10 s at -O1 in Release. Sanitized
# builds: -O0 (the instrumentation checks as much). Release: -O1 for test bodies only;
# what ships keeps the build type's level. The libraries the code calls (core, sim,
# capture, daemon) keep theirs, so their hot loops run as fast as before.
# Test bodies that run numerics inline (Eigen, OpenCV templates in core/ headers:
# tests/core, tests/sim, tests/codec) keep the build's level: they set
# GYROD_TEST_BODIES_RUN_NUMERICS in their directory.
if(GYROD_SANITIZE)
  set(GYROD_GLUE_OPTIMIZATION -O0)
  set(GYROD_TEST_BODY_OPTIMIZATION -O0)
elseif(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(GYROD_GLUE_OPTIMIZATION "")
  set(GYROD_TEST_BODY_OPTIMIZATION -O1)
else()
  set(GYROD_GLUE_OPTIMIZATION "")
  set(GYROD_TEST_BODY_OPTIMIZATION "")
endif()

# gyrod_glue_target(<target>): compiled at the glue level (after the build type's flags,
# so it wins).
function(gyrod_glue_target target)
  if(GYROD_GLUE_OPTIMIZATION)
    target_compile_options(${target} PRIVATE ${GYROD_GLUE_OPTIMIZATION})
  endif()
endfunction()

# gyrod_target_defaults(<target>): the project's warning set and include root.
function(gyrod_target_defaults target)
  target_link_libraries(${target} PRIVATE gyrod_compile_options)
endfunction()
