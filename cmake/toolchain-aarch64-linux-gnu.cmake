# Cross-compiling gyrod for arm64 with Debian multiarch (scripts/cross-test arm64):
# crossbuild-essential-arm64's compilers, the :arm64 -dev packages' libraries in
# /usr/lib/aarch64-linux-gnu and their .pc files, and qemu-user to run what was built
# (ctest, and the programs the build itself runs).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# Only the arm64 packages' pkg-config files, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
# qemu-aarch64-static finds the arm64 loader and libraries under / (multiarch paths).
find_program(GYROD_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${GYROD_QEMU_AARCH64} -L /)
# GCC's aarch64 note that passing some structs (std::pair<double, double>) changed in
# GCC 10 (-Wpsabi): it concerns only linking with code built by GCC 9 or older, which
# Debian 12's arm64 packages are not.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
