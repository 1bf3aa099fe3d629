# gyrod_capture: V4L2, the fake V4L2 device, recordings, decoding, the frame queue. -> core, sim
add_library(gyrod_capture STATIC
  image_sequence_writer.cpp
)
gyrod_target_defaults(gyrod_capture)
target_link_libraries(gyrod_capture
  PUBLIC gyrod_core gyrod_sim ext::opencv_core
  PRIVATE ext::opencv_imgcodecs)
