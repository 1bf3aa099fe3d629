# gyrod_link, the total station on a serial port: the serial seam, GeoCOM,
# the client, the simulated total station on a pty. -> core (angles), capture (logging,
# UniqueFd, thread names)
add_library(gyrod_link STATIC
  # the serial seam and its implementations
  kernel_serial_io.cpp
  faulty_serial_io.cpp
  serial_port.cpp
  # GeoCOM
  geocom_codec.cpp
  geocom_return_codes.cpp
  geocom_rpc.cpp
  geocom_client.cpp
  total_station.cpp
  # the simulated instrument
  alidade.cpp
  station_faults.cpp
  # readings at one setting
  setting_average.cpp
  simulated_station.cpp
  # automatic tracking: the control loop (pure; the link's stretch goal, simulated only)
  tracking_controller.cpp
)
gyrod_target_defaults(gyrod_link)
target_link_libraries(gyrod_link
  PUBLIC gyrod_core gyrod_capture Threads::Threads
  PRIVATE util)
