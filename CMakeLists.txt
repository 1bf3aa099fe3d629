cmake_minimum_required(VERSION 3.25)
project(gyrod VERSION 0.1.0 LANGUAGES C CXX)

# gyrod: real-time acquisition of a tape-suspended surveying gyroscope's display.
# Targets and their one-way dependencies (see docs/ARCHITECTURE.md):
#   gyrod_core     pure computation: readout, fit, north. No I/O, threads or clocks.
#   gyrod_sim      the simulated gyro display (ground truth)          -> core
#   gyrod_capture  V4L2, the fake device, recordings, the frame queue  -> core, sim
#   gyrod_config   the TOML configuration                             -> core
#   gyrod_daemon   pipeline, socket, LEDs, journal                    -> all of the above
#   tools/         gyrosim, gyroctl                                    -> whatever they need

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GYROD_WERROR "Treat warnings as errors" ON)
set(GYROD_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
option(GYROD_BUILD_TESTS "Build the test suite" ON)
option(GYROD_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer executables of the fuzz harnesses (tests/fuzz; clang only, scripts/run-fuzz).
# Never part of CI: a normal build replays the harnesses' seed corpus instead.
option(GYROD_FUZZ "Build the libFuzzer targets (clang)" OFF)
# Unity builds compile a folder's sources in batches: the heavy headers (nlohmann,
# CLI11, Eigen, OpenCV, GoogleTest) are parsed and their templates instantiated once per
# batch instead of once per file, which halves a clean build (the CI's cost). Turn it
# off for quick incremental rebuilds of one file: -DGYROD_UNITY_BUILD=OFF.
option(GYROD_UNITY_BUILD "Compile each target's sources in batches" ON)
if(GYROD_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GyrodDependencies)
include(GyrodCompileOptions)

add_subdirectory(core)
add_subdirectory(codec)
add_subdirectory(sim)
add_subdirectory(capture)
add_subdirectory(config)
add_subdirectory(link)
add_subdirectory(daemon)
add_subdirectory(tools)

# Man pages from the docs (pandoc) and the install() rules (cmake --install, debian/).
include(GyrodManPages)
include(GyrodInstall)

# Support for the tests and the benches (the counting allocator).
if(GYROD_BUILD_TESTS OR GYROD_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(GYROD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GYROD_BUILD_TESTS OR GYROD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GYROD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
