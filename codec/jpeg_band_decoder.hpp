#pragma once
// Decodes only some rows of a JPEG to 8-bit grey (the luma), with libjpeg-turbo's
// libjpeg API (partial decoding, jpeg_skip_scanlines): rows above a band are
// entropy-decoded but not transformed (no IDCT, no colour work), rows below the last
// band are not decoded at all. The rows it writes are bit for bit what a full decode
// (TurboJPEG, TJPF_GRAY, accurate IDCT) writes; the other rows of `out` are not
// touched. For the MJPEG frames of a camera whose readout needs a few bands of rows.
//
// Errors: a damaged, truncated or unsupported JPEG, and any libjpeg warning (corrupt
// data, premature end: what TurboJPEG's TJFLAG_STOPONWARNING rejects), make decode()
// return false with libjpeg's message, never throw or print. libjpeg reports errors
// through error_exit(), which must not return: it longjmp()s back into the one
// function that called setjmp(), and nothing between the two has a destructor (only
// libjpeg's C frames and plain values), so no C++ object is skipped. Damage below the
// last band row is not seen (those bytes are not decoded).
//
// One decompressor, created once; every call reuses it (libjpeg's per-image pools
// come from malloc, as TurboJPEG's do, not from operator new).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "codec/row_bands.hpp"

namespace gyrod::codec {

enum class BandDecodeStatus { ok, corrupt, wrong_size };

class JpegBandDecoder {
 public:
  /// Throws SystemError if libjpeg cannot create a decompressor (out of memory).
  JpegBandDecoder();
  ~JpegBandDecoder();
  JpegBandDecoder(const JpegBandDecoder&) = delete;
  JpegBandDecoder& operator=(const JpegBandDecoder&) = delete;

  /// Decodes the rows `bands` names (cut to the image; empty: every row) of `jpeg`,
  /// which must be `width` x `height`, into `out` (row y at out + y * stride). Rows not
  /// named are left as they are. wrong_size: the JPEG is another size (nothing written).
  BandDecodeStatus decode_grey(std::span<const std::uint8_t> jpeg, int width, int height, const RowBands& bands,
                               std::uint8_t* out, std::size_t stride);

  /// libjpeg's message for the last corrupt JPEG.
  [[nodiscard]] std::string_view last_error() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace gyrod::codec
