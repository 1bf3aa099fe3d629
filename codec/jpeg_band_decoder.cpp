#include "codec/jpeg_band_decoder.hpp"

#include <algorithm>
#include <array>
#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE and size_t declared first
#include <string>

#include <jpeglib.h>

#include "core/error.hpp"

namespace gyrod::codec {

// Named (not anonymous): JpegBandDecoder::State holds one.
namespace jpeg_band_detail {

// libjpeg's error manager, extended with where error_exit() jumps and its message. `pub`
// first: libjpeg hands back a pointer to it, which is a pointer to the whole.
struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

}  // namespace jpeg_band_detail

namespace {

using jpeg_band_detail::ErrorManager;

ErrorManager& manager_of(j_common_ptr cinfo) {
  return *reinterpret_cast<ErrorManager*>(cinfo->err);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
}

// Must not return (libjpeg's contract): back to the setjmp() in guarded().
[[noreturn]] void error_exit(j_common_ptr cinfo) {
  ErrorManager& m = manager_of(cinfo);
  (*cinfo->err->format_message)(cinfo, m.message);
  std::longjmp(m.jump, 1);  // NOLINT(cert-err52-cpp): only C frames and plain values lie in between
}

void emit_message(j_common_ptr cinfo, int level) {
  // level < 0: a warning (corrupt data, premature end of data). A damaged frame read as
  // data would be wrong pixels: stop, as TurboJPEG does with TJFLAG_STOPONWARNING.
  if (level < 0) error_exit(cinfo);
  // level >= 0: trace messages, never shown.
}

void output_message(j_common_ptr /*cinfo*/) {}  // never print to stderr

// One decode, as plain values: it lives across a possible longjmp.
struct Job {
  const std::uint8_t* data = nullptr;
  unsigned long size = 0;
  int width = 0;
  int height = 0;
  const RowRange* ranges = nullptr;
  int count = 0;
  std::uint8_t* out = nullptr;
  std::size_t stride = 0;
  BandDecodeStatus status = BandDecodeStatus::corrupt;
};

constexpr JDIMENSION kRowsPerRead = 16;

// Only libjpeg calls and plain values: error_exit() may longjmp out of any of them.
void run(j_decompress_ptr cinfo, Job& job) {
  jpeg_mem_src(cinfo, job.data, job.size);
  jpeg_read_header(cinfo, TRUE);  // an image is required: a tables-only stream is an error
  if (cinfo->image_width != static_cast<JDIMENSION>(job.width) ||
      cinfo->image_height != static_cast<JDIMENSION>(job.height)) {
    job.status = BandDecodeStatus::wrong_size;
    return;
  }
  cinfo->out_color_space = JCS_GRAYSCALE;  // the luma only: no chroma IDCT, no upsampling
  cinfo->dct_method = JDCT_ISLOW;          // TurboJPEG's default: the same pixels as a full decode
  cinfo->do_fancy_upsampling = TRUE;
  jpeg_start_decompress(cinfo);
  for (int i = 0; i < job.count; ++i) {
    const RowRange r = job.ranges[i];
    if (static_cast<JDIMENSION>(r.begin) > cinfo->output_scanline) {
      jpeg_skip_scanlines(cinfo, static_cast<JDIMENSION>(r.begin) - cinfo->output_scanline);
    }
    while (cinfo->output_scanline < static_cast<JDIMENSION>(r.end)) {
      std::array<JSAMPROW, kRowsPerRead> rows{};
      const JDIMENSION first = cinfo->output_scanline;
      const JDIMENSION want = std::min(static_cast<JDIMENSION>(r.end) - first, kRowsPerRead);
      for (JDIMENSION k = 0; k < want; ++k) rows[k] = job.out + (first + k) * job.stride;
      if (jpeg_read_scanlines(cinfo, rows.data(), want) == 0) {
        // Cannot happen with a memory source (it never suspends); never loop on it.
        std::snprintf(manager_of(reinterpret_cast<j_common_ptr>(cinfo)).message, JMSG_LENGTH_MAX,  // NOLINT
                      "libjpeg returned no rows at row %u", first);
        job.status = BandDecodeStatus::corrupt;
        return;
      }
    }
  }
  job.status = BandDecodeStatus::ok;
}

// The one setjmp(): 0 if run() returned, 1 if libjpeg gave up (error_exit). Nothing with
// a destructor lives here or in run(), and no local is read after the jump.
int guarded(j_decompress_ptr cinfo, ErrorManager& errors, Job& job) {
  if (setjmp(errors.jump) != 0) return 1;  // NOLINT(cert-err52-cpp)
  run(cinfo, job);
  return 0;
}

int guarded_create(j_decompress_ptr cinfo, ErrorManager& errors) {
  if (setjmp(errors.jump) != 0) return 1;  // NOLINT(cert-err52-cpp)
  jpeg_create_decompress(cinfo);
  return 0;
}

}  // namespace

struct JpegBandDecoder::State {
  jpeg_decompress_struct cinfo{};
  jpeg_band_detail::ErrorManager errors{};
  bool created = false;
};

JpegBandDecoder::JpegBandDecoder() : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.cinfo.err = jpeg_std_error(&s.errors.pub);
  s.errors.pub.error_exit = error_exit;
  s.errors.pub.emit_message = emit_message;
  s.errors.pub.output_message = output_message;
  if (guarded_create(&s.cinfo, s.errors) != 0) {
    throw SystemError(std::string("libjpeg: cannot create a decompressor: ") + s.errors.message, 0);
  }
  s.created = true;
}

JpegBandDecoder::~JpegBandDecoder() {
  if (state_ && state_->created) jpeg_destroy_decompress(&state_->cinfo);
}

BandDecodeStatus JpegBandDecoder::decode_grey(std::span<const std::uint8_t> jpeg, int width, int height,
                                              const RowBands& bands, std::uint8_t* out, std::size_t stride) {
  State& s = *state_;
  s.errors.message[0] = '\0';
  if (jpeg.empty()) {
    std::snprintf(s.errors.message, JMSG_LENGTH_MAX, "empty JPEG data");  // NOLINT
    return BandDecodeStatus::corrupt;
  }
  if (width <= 0 || height <= 0 || out == nullptr || stride < static_cast<std::size_t>(width)) {
    std::snprintf(s.errors.message, JMSG_LENGTH_MAX, "no room for a %dx%d image", width, height);  // NOLINT
    return BandDecodeStatus::wrong_size;
  }
  RowBands rows = bands.clipped(height);
  if (bands.empty()) rows.add(0, height);
  Job job;
  job.data = jpeg.data();
  job.size = static_cast<unsigned long>(jpeg.size());
  job.width = width;
  job.height = height;
  job.ranges = rows.ranges().data();
  job.count = static_cast<int>(rows.ranges().size());
  job.out = out;
  job.stride = stride;
  const int jumped = guarded(&s.cinfo, s.errors, job);
  // The rows below the last band are never decoded: abort, which also readies the
  // decompressor for the next image after an error.
  jpeg_abort_decompress(&s.cinfo);
  if (jumped != 0) return BandDecodeStatus::corrupt;
  return job.status;
}

std::string_view JpegBandDecoder::last_error() const {
  return state_->errors.message;
}

}  // namespace gyrod::codec
