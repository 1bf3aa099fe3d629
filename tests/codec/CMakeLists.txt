# tests for gyrod_codec: each decoder against OpenCV's imgcodecs as the reference
# Test bodies here run Eigen/OpenCV numerics inline: the build type's optimisation
# (cmake/GyrodCompileOptions.cmake).
set(GYROD_TEST_BODIES_RUN_NUMERICS ON)
gyrod_add_gtest(codec_test
  SOURCES codec_test.cpp
  LIBS gyrod_codec ext::opencv_imgcodecs ext::opencv_imgproc)

# gyrod keeps OpenCV's imgcodecs and videoio (and their ~250 libraries) out of its
# process: they are in the media module, loaded only for video replays.
add_test(NAME codec.gyrod_links_no_imgcodecs
  COMMAND sh -c "if ldd \"$1\" | grep -E 'libopencv_(imgcodecs|videoio)'; then echo \"$1 links OpenCV imgcodecs/videoio: keep them in the media module\"; exit 1; fi; ldd \"$1\" | grep -q libopencv_core" sh $<TARGET_FILE:gyrod>)
