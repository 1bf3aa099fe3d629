#include "capture/v4l2ctl_hdr_source.hpp"

#include <cmath>

#include <arpa/inet.h>

#include "capture/timestamp_source.hpp"
#include "codec/turbojpeg_handle.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

namespace {

constexpr std::uint32_t kHdrId = v4l2_fourcc('V', 'h', 'd', 'r');

bool read_be32(std::FILE* f, std::uint32_t& value) {
  std::uint32_t v = 0;
  if (std::fread(&v, 1, sizeof v, f) != sizeof v) return false;
  value = ntohl(v);
  return true;
}

}  // namespace

bool V4l2CtlHdrSource::is_hdr_file(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  std::uint32_t id = 0;
  return f && read_be32(f.get(), id) && id == kHdrId;
}

V4l2CtlHdrSource::V4l2CtlHdrSource(const std::filesystem::path& path, const HdrFileFormat& hint) : path_(path) {
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_ || !read_payload(first_)) {
    throw InputError(path.string() + " is not a v4l2-ctl --stream-to-hdr file with at least one frame");
  }
  have_first_ = true;
  const bool looks_jpeg = first_.size() >= 2 && first_[0] == 0xFF && first_[1] == 0xD8;
  const PixelFormat kind = hint.pixel_format.value_or(looks_jpeg ? PixelFormat::mjpeg : PixelFormat::grey);
  if (!hint.pixel_format && !looks_jpeg) {
    throw InputError(path.string() +
                     ": a --stream-to-hdr file does not say its format: set [camera] format, width "
                     "and height to what it was recorded with");
  }
  std::uint32_t width = hint.width_px;
  std::uint32_t height = hint.height_px;
  if (kind == PixelFormat::mjpeg) {
    auto tj = codec::make_jpeg_decompressor();
    int w = 0;
    int h = 0;
    int subsampling = 0;
    int colorspace = 0;
    if (tjDecompressHeader3(tj.get(), first_.data(), static_cast<unsigned long>(first_.size()), &w, &h, &subsampling,
                            &colorspace) != 0) {
      throw InputError(path.string() + ": the first frame is not a readable JPEG");
    }
    width = static_cast<std::uint32_t>(w);
    height = static_cast<std::uint32_t>(h);
  } else if (width == 0 || height == 0) {
    throw InputError(path.string() + ": a " + std::string(to_string(kind)) +
                     " --stream-to-hdr file needs [camera] width and height");
  }
  format_ = packed_format(kind, width, height);
  if (kind != PixelFormat::mjpeg && first_.size() < static_cast<std::size_t>(format_.size_image)) {
    throw InputError(path.string() + ": frames of " + std::to_string(first_.size()) + " bytes are too small for " +
                     std::string(to_string(kind)) + " " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (hint.fps > 0.0) fps_ = hint.fps;
}

bool V4l2CtlHdrSource::read_payload(std::vector<std::uint8_t>& bytes) {
  std::uint32_t id = 0;
  std::uint32_t length = 0;
  if (!read_be32(file_.get(), id) || id != kHdrId || !read_be32(file_.get(), length) || length > (64U << 20)) {
    return false;
  }
  bytes.resize(length);
  return std::fread(bytes.data(), 1, length, file_.get()) == length;
}

bool V4l2CtlHdrSource::next(SourceFrame& frame) {
  if (have_first_) {
    frame.bytes.swap(first_);
    have_first_ = false;
  } else if (!read_payload(frame.bytes)) {
    return false;  // end of file, or a record cut short
  }
  frame.sequence = index_;
  frame.timestamp_us = std::llround(static_cast<double>(index_) * 1e6 / fps_);
  frame.timestamp_flags = timestamp_flags(TimestampSource::unknown);  // nominal: the file has no times
  ++index_;
  return true;
}

std::string V4l2CtlHdrSource::describe() const {
  return "v4l2-ctl --stream-to-hdr file " + path_.string() + " (" + std::string(to_string(format_.pixel_format)) + " " +
         std::to_string(format_.width_px) + "x" + std::to_string(format_.height_px) + ")";
}

}  // namespace gyrod::capture
