# install() rules: what `cmake --install` and the Debian package (debian/rules) put where.
# With CMAKE_INSTALL_PREFIX=/usr (the package):
#   /usr/sbin/gyrod, /usr/bin/gyroctl                 the daemon and its client
#   GYROD_MODULE_INSTALL_DIR (/usr/lib/gyrod for the package; compiled into gyrod)
#                                                     gyrod-opencv-media.so
#   /usr/lib/systemd/system/gyrod.service             the unit, ExecStart pointing at sbin
#   /usr/lib/sysusers.d/gyrod.conf                    the gyrod user and the gpio group
#   /usr/lib/udev/rules.d/60-gyrod-gpio.rules         /dev/gpiochip* for the gpio group
#   /etc/gyrod/gyrod.toml                             the commented example config
#   /usr/share/doc/gyrod/                             README and the admin's and surveyor's docs
#   /usr/share/man/man{1,5,8}/                        gyroctl(1), gyrod.toml(5), gyrod(8)
# scripts/install-systemd does the same by hand for a build tree (under /usr/local).
include(GNUInstallDirs)

# systemd, sysusers and udev files live under <prefix>/lib, never under a multiarch
# libdir. Relative paths are relative to CMAKE_INSTALL_PREFIX.
set(GYROD_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING "Where the unit is installed")
set(GYROD_SYSUSERS_DIR "lib/sysusers.d" CACHE STRING "Where the sysusers file is installed")
set(GYROD_UDEV_RULES_DIR "lib/udev/rules.d" CACHE STRING "Where the udev rule is installed")

install(TARGETS gyrod RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
install(TARGETS gyroctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gyrod_opencv_media LIBRARY DESTINATION ${GYROD_MODULE_INSTALL_DIR})

# The unit in the repository runs /usr/local/bin/gyrod (scripts/install-systemd); the
# installed one runs the installed gyrod and names the installed docs.
file(READ ${PROJECT_SOURCE_DIR}/systemd/gyrod.service gyrod_unit)
string(REPLACE "/usr/local/bin/gyrod" "${CMAKE_INSTALL_FULL_SBINDIR}/gyrod" gyrod_unit "${gyrod_unit}")
string(REPLACE "/usr/local/share/doc/gyrod" "${CMAKE_INSTALL_FULL_DOCDIR}" gyrod_unit "${gyrod_unit}")
string(REPLACE "/etc/gyrod/gyrod.toml" "${CMAKE_INSTALL_FULL_SYSCONFDIR}/gyrod/gyrod.toml" gyrod_unit "${gyrod_unit}")
if(GYROD_BUILD_MAN)
  # Not in the repository's unit: systemd-analyze verify (tests/daemon) checks that man finds them.
  string(REPLACE "Documentation=" "Documentation=man:gyrod(8) man:gyrod.toml(5) " gyrod_unit "${gyrod_unit}")
endif()
string(REPLACE "# Installed by scripts/install-systemd to /etc/systemd/system/gyrod.service."
               "# Installed by gyrod's install rules (cmake/GyrodInstall.cmake)." gyrod_unit
               "${gyrod_unit}")
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/systemd/gyrod.service CONTENT "${gyrod_unit}")
install(FILES ${CMAKE_BINARY_DIR}/systemd/gyrod.service DESTINATION ${GYROD_SYSTEMD_UNIT_DIR})
install(FILES systemd/gyrod.sysusers DESTINATION ${GYROD_SYSUSERS_DIR} RENAME gyrod.conf)
install(FILES systemd/60-gyrod-gpio.rules DESTINATION ${GYROD_UDEV_RULES_DIR})
install(FILES config/gyrod.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/gyrod)
install(FILES README.md docs/config.md docs/protocol.md docs/gyroctl.md docs/gyrod.md docs/north.md docs/leds.md
              docs/journal.md docs/capture.md docs/image-sequence.md docs/recording-format.md docs/packaging.md
              docs/report-page.png systemd/gyrod-realtime.conf
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
