# gyrod_daemon: pipeline seam, socket server, LEDs, journal, systemd glue. -> all
add_library(gyrod_daemon STATIC
  daemon.cpp
  daemon_stats.cpp
  fit_curve.cpp
  frame_recorder.cpp
  frame_ring.cpp
  gpiod_led_backend.cpp
  gyrod_main.cpp
  history_ring.cpp
  journal.cpp
  journal_file.cpp
  journal_part.cpp
  journal_reader.cpp
  journal_recovery.cpp
  json_writer.cpp
  led_controller.cpp
  led_pattern.cpp
  led_status.cpp
  log.cpp
  measurement_ids.cpp
  measurement_annotation.cpp
  measurement_context.cpp
  fit_feed.cpp
  measurement_pipeline.cpp
  measurement_set.cpp
  output_buffer.cpp
  pipeline_factory.cpp
  pipeline_settings.cpp
  processing_loop.cpp
  processing_loop_recorder.cpp
  processing_loop_total_station.cpp
  publisher.cpp
  record_serializer.cpp
  record_reader.cpp
  recorder_records.cpp
  recording_metadata.cpp
  records.cpp
  request.cpp
  snapshot_writer.cpp
  socket_listener.cpp
  socket_server.cpp
  socket_server_history.cpp
  state_directory.cpp
  systemd_notifier.cpp
  total_station_link.cpp
  utc_time.cpp
  write_all.cpp
)
gyrod_target_defaults(gyrod_daemon)
target_compile_definitions(gyrod_daemon PUBLIC GYROD_VERSION="${PROJECT_VERSION}")
target_link_libraries(gyrod_daemon
  PUBLIC gyrod_config gyrod_core gyrod_capture gyrod_sim gyrod_link ext::readerwriterqueue nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::LIBSYSTEMD PkgConfig::LIBGPIOD CLI11::CLI11)

# The daemon executable.
add_executable(gyrod gyrod.cpp)
gyrod_target_defaults(gyrod)
target_link_libraries(gyrod PRIVATE gyrod_daemon)
