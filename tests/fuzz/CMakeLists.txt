# Fuzz harnesses for the request parser, the config loader, the recording
# reader, the image-sequence reader and each image decoder; seeds in corpus/<name>/.
#
# Normal builds (CI): fuzz_seed_replay, every harness in one executable, replays the
# seed corpus as a ctest test (a second or so), so the harnesses keep compiling and
# passing. With -DGYROD_FUZZ=ON (clang; scripts/run-fuzz configures build/fuzz) each
# harness becomes a libFuzzer executable fuzz_<name>; that build is never part of CI.
set(GYROD_FUZZ_SOURCES
  request_fuzz.cpp
  config_loader_fuzz.cpp
  recording_reader_fuzz.cpp
  image_sequence_reader_fuzz.cpp
  image_decoders_fuzz.cpp)
set(GYROD_FUZZ_LIBS gyrod_daemon gyrod_config gyrod_capture gyrod_codec)

if(GYROD_FUZZ)
  # One executable per harness; image_decoders_fuzz.cpp holds four, picked by name.
  foreach(harness request config_loader recording_reader image_sequence_reader)
    add_executable(fuzz_${harness} ${harness}_fuzz.cpp)
    gyrod_target_defaults(fuzz_${harness})
    target_compile_definitions(fuzz_${harness} PRIVATE GYROD_LIBFUZZER)
    target_link_libraries(fuzz_${harness} PRIVATE ${GYROD_FUZZ_LIBS})
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  endforeach()
  foreach(decoder png_decoder jpeg_decoder pnm_decoder camera_buffer_decoder)
    add_executable(fuzz_${decoder} image_decoders_fuzz.cpp)
    gyrod_target_defaults(fuzz_${decoder})
    target_compile_definitions(fuzz_${decoder} PRIVATE GYROD_LIBFUZZER GYROD_FUZZ_ONLY_${decoder})
    target_link_libraries(fuzz_${decoder} PRIVATE ${GYROD_FUZZ_LIBS})
    target_link_options(fuzz_${decoder} PRIVATE -fsanitize=fuzzer)
  endforeach()
else()
  add_executable(fuzz_seed_replay seed_replay_main.cpp ${GYROD_FUZZ_SOURCES})
  gyrod_target_defaults(fuzz_seed_replay)
  target_link_libraries(fuzz_seed_replay PRIVATE ${GYROD_FUZZ_LIBS})
  add_test(NAME fuzz.seed_replay COMMAND fuzz_seed_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  set_tests_properties(fuzz.seed_replay PROPERTIES LABELS "fuzz")
endif()
