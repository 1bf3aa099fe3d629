#pragma once
// A fake device's frames from a `v4l2-ctl --stream-to-hdr` file: per frame the
// big-endian fourcc 'Vhdr', the big-endian payload length, the payload. The file has no
// format, size or timestamps: MJPEG sizes come from the JPEG headers, GREY and YUYV
// need them from [camera], and frame i is stamped i / fps.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "capture/frame_source.hpp"

namespace gyrod::capture {

struct HdrFileFormat {
  std::optional<PixelFormat> pixel_format;  ///< nullopt: MJPEG if the first payload is a JPEG
  std::uint32_t width_px = 0;               ///< required for GREY and YUYV
  std::uint32_t height_px = 0;
  double fps = 0.0;  ///< 0: 25
};

class V4l2CtlHdrSource final : public FrameSource {
 public:
  /// True if the file starts like a --stream-to-hdr file.
  [[nodiscard]] static bool is_hdr_file(const std::filesystem::path& path);

  /// Throws InputError if the file is not one or the format cannot be determined.
  V4l2CtlHdrSource(const std::filesystem::path& path, const HdrFileFormat& hint);

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override;

 private:
  bool read_payload(std::vector<std::uint8_t>& bytes);

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
  FrameFormat format_;
  double fps_ = 25.0;
  std::int64_t index_ = 0;
  std::vector<std::uint8_t> first_;
  bool have_first_ = false;
};

}  // namespace gyrod::capture
