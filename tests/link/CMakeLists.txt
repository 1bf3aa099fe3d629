# Tests of gyrod_link (issue 17): the codec, the serial port through a real pty and
# injected kernel errors. (The client against the simulated total station: not written yet.)
gyrod_add_gtest(link_geocom_codec_test
  SOURCES geocom_codec_test.cpp
  LIBS gyrod_link)

gyrod_add_gtest(link_serial_port_test
  SOURCES serial_port_test.cpp
  LIBS gyrod_link
  LABELS threads)

