# Tests of gyrod_config.
gyrod_add_gtest(config_test
  SOURCES config_loader_test.cpp config_example_test.cpp config_fuzz_test.cpp source_uri_test.cpp
  LIBS gyrod_config)
target_compile_definitions(config_test PRIVATE GYROD_SOURCE_DIR="${GYROD_SOURCE_DIR}")
