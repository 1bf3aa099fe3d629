# gyrod_capture: V4L2, the fake V4L2 device, recordings, decoding, the frame queue. -> core, codec, sim
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)  # CRC-32 of recording records

add_library(gyrod_capture STATIC
  # the syscall seam and its two implementations
  kernel_device_io.cpp
  fake_v4l2_device.cpp
  fake_controls.cpp
  fault_plan.cpp
  pacing.cpp
  # talking V4L2
  camera_config.cpp
  camera_controls.cpp
  v4l2_camera.cpp
  mapped_buffers.cpp
  sequence_tracker.cpp
  payload_check.cpp
  # the capture thread, the queue, decoding
  buffer_lease.cpp
  capture.cpp
  frame.cpp
  grey_decoder.cpp
  mjpeg_encoder.cpp
  pixel_format.cpp
  timestamp_guard.cpp
  timestamp_source.cpp
  log.cpp
  open_capture.cpp
  first_camera.cpp
  # frame sources for the fake device, recordings
  grey_image_file.cpp
  media_module.cpp
  image_sequence_reader.cpp
  image_sequence_source.cpp
  image_sequence_writer.cpp
  recording_format.cpp
  recording_reader.cpp
  recording_source.cpp
  recording_writer.cpp
  simulator_source.cpp
  v4l2ctl_hdr_source.cpp
  video_file_source.cpp
)
gyrod_target_defaults(gyrod_capture)
target_link_libraries(gyrod_capture
  PUBLIC gyrod_core gyrod_codec gyrod_sim ext::opencv_core ext::readerwriterqueue PkgConfig::TURBOJPEG Threads::Threads
  PRIVATE ext::opencv_imgproc PkgConfig::ZLIB ${CMAKE_DL_LIBS})

# The OpenCV media module (capture/media_module.hpp): video files and uncommon image
# formats through imgcodecs/videoio, dlopen()ed by gyrod only when a replay needs it.
# Built beside every build's programs, so the build tree finds its own module.
set(GYROD_MODULE_INSTALL_DIR "/usr/local/lib/gyrod" CACHE PATH "Where scripts/install-systemd puts gyrod's modules")
add_library(gyrod_opencv_media MODULE opencv_media_module.cpp)
gyrod_target_defaults(gyrod_opencv_media)
set_target_properties(gyrod_opencv_media PROPERTIES
  PREFIX "" OUTPUT_NAME "gyrod-opencv-media"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/gyrod)
target_link_libraries(gyrod_opencv_media
  PRIVATE ext::opencv_core ext::opencv_imgproc ext::opencv_imgcodecs ext::opencv_videoio)
add_dependencies(gyrod_capture gyrod_opencv_media)
set_source_files_properties(media_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "GYROD_BUILD_ROOT=\"${CMAKE_BINARY_DIR}\";GYROD_BUILD_MODULE_DIR=\"${CMAKE_BINARY_DIR}/lib/gyrod\";GYROD_INSTALL_MODULE_DIR=\"${GYROD_MODULE_INSTALL_DIR}\"")
