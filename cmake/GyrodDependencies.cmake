# Every external dependency is a Debian 12 package installed by scripts/install-deps.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod>=1.6 libgpiod<2)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
# gyroctl report: PDF, SVG and PNG pages and figures (cairo's own surfaces)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo>=1.16 cairo-pdf cairo-svg cairo-png)

find_path(READERWRITERQUEUE_INCLUDE_DIR readerwriterqueue/readerwritercircularbuffer.h REQUIRED)
add_library(gyrod_ext_readerwriterqueue INTERFACE)
target_include_directories(gyrod_ext_readerwriterqueue SYSTEM INTERFACE ${READERWRITERQUEUE_INCLUDE_DIR})
add_library(ext::readerwriterqueue ALIAS gyrod_ext_readerwriterqueue)

# Debian splits OpenCV into component packages (libopencv-core-dev, ...), and only the
# full libopencv-dev ships OpenCVConfig.cmake. Import exactly the components we use.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(component core imgproc imgcodecs videoio)
  find_library(OPENCV_${component}_LIBRARY opencv_${component} REQUIRED)
  add_library(ext::opencv_${component} UNKNOWN IMPORTED)
  set_target_properties(ext::opencv_${component} PROPERTIES
    IMPORTED_LOCATION ${OPENCV_${component}_LIBRARY}
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR}
    INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()

if(GYROD_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()
if(GYROD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
