# Tests of gyrod_daemon.
gyrod_add_gtest(daemon_unit_test
  SOURCES json_writer_test.cpp record_serializer_test.cpp request_test.cpp measurement_set_test.cpp measurement_ids_test.cpp
          reading_request_test.cpp measurement_annotation_test.cpp
          output_buffer_test.cpp led_test.cpp watchdog_gate_test.cpp
  LIBS gyrod_daemon)

# What the daemon's tests share: a socket client, a child process, reading gyrod's
# output, simulated replays.
add_library(gyrod_daemon_test_support STATIC test_client.cpp child_process.cpp output_text.cpp simulated_replay.cpp)
gyrod_target_defaults(gyrod_daemon_test_support)
target_link_libraries(gyrod_daemon_test_support PUBLIC gyrod_daemon gyrod_capture gyrod_sim GTest::gtest)

gyrod_add_gtest(daemon_socket_test
  SOURCES socket_server_test.cpp socket_listener_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support
  LABELS threads)

gyrod_add_gtest(daemon_journal_test
  SOURCES journal_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support
  LABELS threads)

# The recorder's ring and the recorder itself (RECORD, SNAPSHOT), in-process.
gyrod_add_gtest(daemon_recorder_test
  SOURCES frame_ring_test.cpp frame_recorder_test.cpp
  LIBS gyrod_daemon
  LABELS threads)

# TEST ONLY: gyrod with the test fake pipeline, for the end-to-end tests and benches.
add_library(gyrod_test_fake_pipeline STATIC test_fake_pipeline.cpp)
gyrod_target_defaults(gyrod_test_fake_pipeline)
target_link_libraries(gyrod_test_fake_pipeline PUBLIC gyrod_daemon)
add_executable(gyrod_with_test_fake_pipeline gyrod_with_test_fake_pipeline.cpp)
gyrod_target_defaults(gyrod_with_test_fake_pipeline)
target_link_libraries(gyrod_with_test_fake_pipeline PRIVATE gyrod_test_fake_pipeline)

gyrod_add_gtest(daemon_e2e_test
  SOURCES gyrod_e2e_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support
  LABELS threads)
add_dependencies(daemon_e2e_test gyrod gyrod_with_test_fake_pipeline)
target_compile_definitions(daemon_e2e_test PRIVATE
  GYROD_BIN="$<TARGET_FILE:gyrod>"
  GYROD_TEST_FAKE_BIN="$<TARGET_FILE:gyrod_with_test_fake_pipeline>"
  GYROD_SOURCE_DIR="${GYROD_SOURCE_DIR}")

add_test(NAME daemon.systemd_units
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_test.sh $<TARGET_FILE:gyrod> ${GYROD_SOURCE_DIR}
          $<TARGET_FILE:gyrod_opencv_media>)
set_tests_properties(daemon.systemd_units PROPERTIES LABELS "daemon" SKIP_RETURN_CODE 77)

# The shipped gyrod on simulated recordings (the acceptance checks' call).
gyrod_add_gtest(daemon_replay_e2e_test
  SOURCES gyrod_replay_e2e_test.cpp
  LIBS gyrod_daemon_test_support
  LABELS threads)
add_dependencies(daemon_replay_e2e_test gyrod)
target_compile_definitions(daemon_replay_e2e_test PRIVATE GYROD_BIN="$<TARGET_FILE:gyrod>")

# TEST ONLY: the shipped gyrod's pipeline with LEDs written to a file ($GYROD_FAKE_LEDS).
add_executable(gyrod_with_file_leds gyrod_with_file_leds.cpp)
gyrod_target_defaults(gyrod_with_file_leds)
target_link_libraries(gyrod_with_file_leds PRIVATE gyrod_daemon)

# The shipped gyrod's real pipeline when things go wrong: camera unplug/replug and the
# other drill faults, SIGKILL and journal recovery, SIGTERM and the LEDs' exit state.
gyrod_add_gtest(daemon_pipeline_faults_test
  SOURCES gyrod_pipeline_faults_test.cpp
  LIBS gyrod_daemon_test_support
  LABELS threads)
add_dependencies(daemon_pipeline_faults_test gyrod gyrod_with_file_leds)
target_compile_definitions(daemon_pipeline_faults_test PRIVATE
  GYROD_BIN="$<TARGET_FILE:gyrod>"
  GYROD_WITH_FILE_LEDS_BIN="$<TARGET_FILE:gyrod_with_file_leds>")

# No allocation per frame on the integrated path (the counting allocator replaces the
# global operator new).
gyrod_add_gtest(daemon_pipeline_allocation_test
  SOURCES measurement_pipeline_allocation_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support gyrod_counting_allocator
  LABELS threads)

# Hardening: gyrod attacked as a hostile local client would, and fed damaged inputs.
gyrod_add_gtest(daemon_hardening_test
  SOURCES hardening_daemon_test.cpp hardening_inputs_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support
  LABELS threads)
add_dependencies(daemon_hardening_test gyrod gyrod_with_test_fake_pipeline)
target_compile_definitions(daemon_hardening_test PRIVATE
  GYROD_BIN="$<TARGET_FILE:gyrod>"
  GYROD_TEST_FAKE_BIN="$<TARGET_FILE:gyrod_with_test_fake_pipeline>")

gyrod_add_gtest(daemon_pipeline_settings_test
  SOURCES pipeline_settings_test.cpp
  LIBS gyrod_daemon)

# The shipped gyrod on a camera that moves (a knock, a drift): readings through the ticks.
# Not labelled threads: gyrod's threads run under TSan in the replay and fault tests
# already; this one checks the readout, and took 163 s of the TSan stage for it.
gyrod_add_gtest(daemon_camera_motion_e2e_test
  SOURCES camera_motion_e2e_test.cpp
  LIBS gyrod_daemon_test_support)
add_dependencies(daemon_camera_motion_e2e_test gyrod)
target_compile_definitions(daemon_camera_motion_e2e_test PRIVATE GYROD_BIN="$<TARGET_FILE:gyrod>")

# HISTORY and JOURNAL: the history ring, and both requests through the
# socket server; the counting allocator proves frames cost the history no allocation.
gyrod_add_gtest(daemon_history_test
  SOURCES history_ring_test.cpp socket_history_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support gyrod_counting_allocator
  LABELS threads)

# The total station's thread with the simulated instrument on a pty.
gyrod_add_gtest(daemon_total_station_test
  SOURCES total_station_link_test.cpp
  LIBS gyrod_daemon
  LABELS threads)

# The shipped gyrod on its simulator with the simulated total station, over its socket.
gyrod_add_gtest(daemon_total_station_e2e_test
  SOURCES total_station_e2e_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support
  LABELS threads)
add_dependencies(daemon_total_station_e2e_test gyrod)
target_compile_definitions(daemon_total_station_e2e_test PRIVATE GYROD_BIN="$<TARGET_FILE:gyrod>")
