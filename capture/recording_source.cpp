#include "capture/recording_source.hpp"

#include <algorithm>
#include <cmath>

#include "capture/timestamp_source.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

RecordingSource::RecordingSource(const std::filesystem::path& path, LogSink log)
    : path_(path), reader_(path), log_(std::move(log)) {
  if (!reader_.next(pending_, pending_payload_)) {
    throw InputError(path.string() + " holds no complete frame (" + reader_.end_reason() + ")");
  }
  have_pending_ = true;
  const auto kind = pixel_format_from_fourcc(pending_.fourcc);
  if (!kind) {
    throw InputError(path.string() + ": recorded pixel format " + fourcc_string(pending_.fourcc) +
                     " is not one gyrod decodes");
  }
  format_.pixel_format = *kind;
  format_.fourcc = pending_.fourcc;
  format_.width_px = pending_.width_px;
  format_.height_px = pending_.height_px;
  format_.bytes_per_line = pending_.bytes_per_line;
  const std::uint64_t packed = static_cast<std::uint64_t>(pending_.width_px) * pending_.height_px *
                               (*kind == PixelFormat::mjpeg ? 2 : bytes_per_pixel(*kind));
  format_.size_image = static_cast<std::uint32_t>(std::min<std::uint64_t>(packed, kMaxFrameBytes));
  const auto& meta = reader_.metadata();
  if (meta.contains("format") && meta["format"].is_object()) {
    const auto& f = meta["format"];
    if (f.contains("fps") && f["fps"].is_number()) {
      const double fps = f["fps"].get<double>();
      if (std::isfinite(fps) && fps > 0.0 && fps <= 1000.0) fps_ = fps;
    }
    if (f.contains("size_image") && f["size_image"].is_number_unsigned()) {
      // The camera's buffer size, a hint: taken only if it is one (a header may say 4 GiB).
      const auto recorded = f["size_image"].get<std::uint64_t>();
      if (recorded <= kMaxFrameBytes) {
        format_.size_image = std::max(format_.size_image, static_cast<std::uint32_t>(recorded));
      } else {
        logf(log_, LogLevel::warning, "recording %s: the header's size_image %llu is not a buffer size; ignored",
             path.c_str(), static_cast<unsigned long long>(recorded));
      }
    }
  }
  format_.size_image = std::max(format_.size_image, static_cast<std::uint32_t>(pending_payload_.size()));
  validate_frame_format(format_, "recording " + path.string());
}

bool RecordingSource::next(SourceFrame& frame) {
  while (true) {
    if (!have_pending_) {
      if (!reader_.next(pending_, pending_payload_)) {
        if (reader_.end() != recording::End::clean) {
          logf(log_, LogLevel::warning, "recording %s: %s; replayed every complete frame before it", path_.c_str(),
               reader_.end_reason().c_str());
        }
        return false;
      }
    }
    have_pending_ = false;
    if (pending_.fourcc != format_.fourcc || pending_.width_px != format_.width_px ||
        pending_.height_px != format_.height_px || pending_.bytes_per_line != format_.bytes_per_line) {
      logf(log_, LogLevel::warning, "recording %s: frame %lld has another format; skipped", path_.c_str(),
           static_cast<long long>(pending_.sequence));
      continue;
    }
    if (pending_payload_.size() > format_.size_image) {
      logf(log_, LogLevel::warning, "recording %s: frame %lld is larger (%zu bytes) than its buffers; skipped",
           path_.c_str(), static_cast<long long>(pending_.sequence), pending_payload_.size());
      continue;
    }
    frame.bytes.swap(pending_payload_);
    frame.sequence = pending_.sequence;
    frame.timestamp_us = pending_.timestamp_us;
    // The recorded flags say what the recorded time is; a time the capture took at
    // dequeue (the driver's clock was not MONOTONIC) is replayed as that, not as the driver's.
    frame.timestamp_flags = timestamp_flags(timestamp_source(pending_.flags));
    return true;
  }
}

std::string RecordingSource::describe() const {
  return "gyrod recording " + path_.string() + " (" + fourcc_string(format_.fourcc) + " " +
         std::to_string(format_.width_px) + "x" + std::to_string(format_.height_px) + ")";
}

}  // namespace gyrod::capture
