# gyrod_codec: image files in memory (PNG, JPEG, PGM/PPM) to and from 8-bit grey, with
# small, well-kept libraries (libpng, libjpeg-turbo, libexif) instead of OpenCV's
# imgcodecs, whose ~250 shared libraries would cost gyrod ~50 MiB of resident memory.
# -> core (errors only)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng16)
pkg_check_modules(LIBEXIF REQUIRED IMPORTED_TARGET libexif)
# libjpeg-turbo's libjpeg API (libjpeg62-turbo-dev): partial decoding of MJPEG frames
# (jpeg_skip_scanlines), which TurboJPEG 2.1 does not offer (jpeg_band_decoder.hpp)
pkg_check_modules(LIBJPEG REQUIRED IMPORTED_TARGET libjpeg)

add_library(gyrod_codec STATIC
  turbojpeg_handle.cpp
  image_kind.cpp
  image_limits.cpp
  jpeg_codec.cpp
  jpeg_band_decoder.cpp
  row_bands.cpp
  exif_orientation.cpp
  png_codec.cpp
  pnm_codec.cpp
)
gyrod_target_defaults(gyrod_codec)
target_link_libraries(gyrod_codec
  PUBLIC gyrod_core ext::opencv_core PkgConfig::TURBOJPEG
  PRIVATE ext::opencv_imgproc PkgConfig::LIBPNG PkgConfig::LIBEXIF PkgConfig::LIBJPEG)
