#include "codec/turbojpeg_handle.hpp"

#include <string>

#include "core/error.hpp"

namespace gyrod::codec {

TurboJpegHandle make_jpeg_decompressor() {
  TurboJpegHandle h(tjInitDecompress());
  if (!h) throw SystemError(std::string("libjpeg-turbo: cannot create a decompressor: ") + tjGetErrorStr2(nullptr), 0);
  return h;
}

TurboJpegHandle make_jpeg_compressor() {
  TurboJpegHandle h(tjInitCompress());
  if (!h) throw SystemError(std::string("libjpeg-turbo: cannot create a compressor: ") + tjGetErrorStr2(nullptr), 0);
  return h;
}

}  // namespace gyrod::codec
