# gyrod_sim: the simulated gyro display, the project's own ground truth. -> core, codec
add_library(gyrod_sim STATIC
  scene_params.cpp
  scene_geometry.cpp
  pointer_profile.cpp
  block_mt19937_64.cpp
  gaussian_table.cpp
  display_renderer.cpp
  display_renderer_warped.cpp
  measurement_simulator.cpp
  params_json.cpp
  set_up.cpp  # a consistent set-up from one instrument
  physical_gyro.cpp  # the paper's (4)-(5) integrated, the alidade as input
)
gyrod_target_defaults(gyrod_sim)
target_link_libraries(gyrod_sim
  PUBLIC gyrod_core gyrod_codec ext::opencv_core nlohmann_json::nlohmann_json
  PRIVATE ext::opencv_imgproc)
