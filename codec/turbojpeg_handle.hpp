#pragma once
// RAII for libjpeg-turbo's TurboJPEG handles.

#include <memory>

#include <turbojpeg.h>

namespace gyrod::codec {

struct TurboJpegDeleter {
  void operator()(void* handle) const { tjDestroy(handle); }
};
using TurboJpegHandle = std::unique_ptr<void, TurboJpegDeleter>;

/// Throw SystemError if libjpeg-turbo cannot create a handle (out of memory).
[[nodiscard]] TurboJpegHandle make_jpeg_decompressor();
[[nodiscard]] TurboJpegHandle make_jpeg_compressor();

}  // namespace gyrod::codec
