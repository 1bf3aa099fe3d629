#include "codec/pnm_codec.hpp"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace gyrod::codec {

namespace {

class PnmScanner {
 public:
  explicit PnmScanner(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  // A decimal header field or ASCII sample, after whitespace and '#' comments.
  std::uint32_t number(const char* what) {
    skip_space_and_comments();
    std::uint64_t value = 0;
    const std::size_t start = at_;
    while (at_ < bytes_.size() && std::isdigit(bytes_[at_]) != 0 && value <= 0xFFFFFFFFULL) {
      value = value * 10 + (bytes_[at_++] - '0');
    }
    if (at_ == start || value > 0xFFFFFFFFULL) throw InputError(std::string("PGM/PPM: bad or missing ") + what);
    return static_cast<std::uint32_t>(value);
  }

  // After maxval: exactly one whitespace byte, then the binary raster.
  std::span<const std::uint8_t> raster(std::size_t size) {
    if (at_ >= bytes_.size() || std::isspace(bytes_[at_]) == 0) throw InputError("PGM/PPM: no whitespace after maxval");
    ++at_;
    if (bytes_.size() - at_ < size) {
      throw InputError("PGM/PPM: truncated (" + std::to_string(bytes_.size() - at_) + " of " + std::to_string(size) +
                       " raster bytes)");
    }
    return bytes_.subspan(at_, size);
  }

 private:
  void skip_space_and_comments() {
    while (at_ < bytes_.size()) {
      if (bytes_[at_] == '#') {
        while (at_ < bytes_.size() && bytes_[at_] != '\n') ++at_;
      } else if (std::isspace(bytes_[at_]) != 0) {
        ++at_;
      } else {
        return;
      }
    }
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 2;  // after the magic "P5"
};

}  // namespace

void decode_pnm_grey(std::span<const std::uint8_t> pnm, cv::Mat& grey, cv::Mat& scratch, const ImageLimits& limits) {
  if (pnm.size() < 2 || pnm[0] != 'P') throw InputError("not a PGM/PPM file");
  const char kind = static_cast<char>(pnm[1]);
  const bool colour = kind == '3' || kind == '6';
  const bool ascii = kind == '2' || kind == '3';
  if (!colour && !ascii && kind != '5') throw InputError(std::string("PGM/PPM: unsupported type P") + kind);
  PnmScanner scan(pnm);
  const std::uint32_t width = scan.number("width");
  const std::uint32_t height = scan.number("height");
  const std::uint32_t maxval = scan.number("maxval");
  try {
    check_image_size(width, height, limits);
  } catch (const InputError& e) {
    throw InputError(std::string("PGM/PPM: ") + e.what());
  }
  if (maxval == 0 || maxval > 65535) throw InputError("PGM/PPM: maxval " + std::to_string(maxval) + " not in 1..65535");
  const int channels = colour ? 3 : 1;
  const bool wide = maxval > 255;
  const std::size_t samples = static_cast<std::size_t>(width) * height * static_cast<std::size_t>(channels);
  // A binary raster must be in the file before memory is taken for it; an ASCII one
  // needs at least a digit per sample.
  if (pnm.size() < samples * (ascii ? 1U : (wide ? 2U : 1U))) {
    throw InputError("PGM/PPM: truncated (" + std::to_string(pnm.size()) + " bytes for " + std::to_string(width) + "x" +
                     std::to_string(height) + " pixels)");
  }
  scratch.create(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(wide ? CV_16U : CV_8U, channels));
  if (ascii) {
    for (std::size_t i = 0; i < samples; ++i) {
      const std::uint32_t v = scan.number("sample");
      if (v > maxval) throw InputError("PGM/PPM: sample " + std::to_string(v) + " above maxval");
      if (wide) {
        scratch.ptr<std::uint16_t>()[i] = static_cast<std::uint16_t>(v);
      } else {
        scratch.ptr<std::uint8_t>()[i] = static_cast<std::uint8_t>(v);
      }
    }
  } else {
    const auto raster = scan.raster(samples * (wide ? 2U : 1U));
    if (wide) {  // big-endian, as the format says
      auto* out = scratch.ptr<std::uint16_t>();
      for (std::size_t i = 0; i < samples; ++i) {
        out[i] = static_cast<std::uint16_t>((raster[2 * i] << 8U) | raster[2 * i + 1]);
      }
    } else {
      std::memcpy(scratch.data, raster.data(), samples);
    }
  }
  if (colour) cv::cvtColor(scratch, scratch, cv::COLOR_RGB2GRAY);
  scratch.convertTo(grey, CV_8U, 255.0 / maxval);
}

void encode_pgm(const cv::Mat& grey, std::vector<std::uint8_t>& out) {
  if (grey.empty() || grey.type() != CV_8UC1) throw InputError("the PGM encoder takes 8-bit grey images (CV_8UC1)");
  char header[48];
  const int header_size = std::snprintf(header, sizeof header, "P5\n%d %d\n255\n", grey.cols, grey.rows);
  const auto row_bytes = static_cast<std::size_t>(grey.cols);
  out.resize(static_cast<std::size_t>(header_size) + row_bytes * static_cast<std::size_t>(grey.rows));
  std::memcpy(out.data(), header, static_cast<std::size_t>(header_size));
  for (int y = 0; y < grey.rows; ++y) {
    std::memcpy(out.data() + header_size + row_bytes * static_cast<std::size_t>(y), grey.ptr(y), row_bytes);
  }
}

}  // namespace gyrod::codec
