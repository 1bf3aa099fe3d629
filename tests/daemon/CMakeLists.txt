# Tests of gyrod_daemon (issue 7).
gyrod_add_gtest(daemon_unit_test
  SOURCES json_writer_test.cpp record_serializer_test.cpp request_test.cpp measurement_set_test.cpp
          output_buffer_test.cpp led_test.cpp
  LIBS gyrod_daemon)

add_library(gyrod_daemon_test_support STATIC test_client.cpp)
gyrod_target_defaults(gyrod_daemon_test_support)
target_link_libraries(gyrod_daemon_test_support PUBLIC gyrod_daemon)

gyrod_add_gtest(daemon_socket_test
  SOURCES socket_server_test.cpp socket_listener_test.cpp
  LIBS gyrod_daemon gyrod_daemon_test_support
  LABELS threads)

gyrod_add_gtest(daemon_journal_test
  SOURCES journal_test.cpp
  LIBS gyrod_daemon
  LABELS threads)
