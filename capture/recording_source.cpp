#include "capture/recording_source.hpp"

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
  format_.size_image = packed_format(*kind, pending_.width_px, pending_.height_px).size_image;
  const auto& meta = reader_.metadata();
  if (meta.contains("format") && meta["format"].is_object()) {
    const auto& f = meta["format"];
    if (f.contains("fps") && f["fps"].is_number() && f["fps"].get<double>() > 0.0) fps_ = f["fps"].get<double>();
    if (f.contains("size_image") && f["size_image"].is_number_unsigned()) {
      format_.size_image = std::max(format_.size_image, f["size_image"].get<std::uint32_t>());
    }
  }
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
