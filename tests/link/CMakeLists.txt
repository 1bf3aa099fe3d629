# Tests of gyrod_link: the codec, the serial port through a real pty and
# injected kernel errors, the client against the simulated total station on a pty.
gyrod_add_gtest(link_geocom_codec_test
  SOURCES geocom_codec_test.cpp
          tracking_controller_test.cpp  # pure: the controller and the closed loop in simulation
  LIBS gyrod_link gyrod_sim)

gyrod_add_gtest(link_serial_port_test
  SOURCES serial_port_test.cpp
  LIBS gyrod_link
  LABELS threads)


gyrod_add_gtest(link_geocom_client_test
  SOURCES geocom_client_test.cpp
  LIBS gyrod_link gyrod_sim
  LABELS threads)
