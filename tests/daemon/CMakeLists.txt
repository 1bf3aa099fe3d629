# Tests of gyrod_daemon (issue 7).
gyrod_add_gtest(daemon_records_test
  SOURCES json_writer_test.cpp record_serializer_test.cpp request_test.cpp measurement_set_test.cpp
          output_buffer_test.cpp
  LIBS gyrod_daemon)
