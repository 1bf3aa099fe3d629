#include "capture/image_sequence_source.hpp"

#include <cmath>
#include <cstring>

#include "capture/timestamp_source.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

ImageSequenceSource::ImageSequenceSource(const std::filesystem::path& directory, LogSink log)
    : reader_(directory), log_(std::move(log)) {
  try {
    reader_.read(0, image_);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the first frame in " + (directory / "frames.csv").string() + ")");
  }
  format_ = packed_format(PixelFormat::grey, static_cast<std::uint32_t>(image_.cols),
                          static_cast<std::uint32_t>(image_.rows));
  // A later frame of another size is refused from its header, before it is decoded.
  reader_.expect_size(format_.width_px, format_.height_px);
  const auto& e = reader_.entries();
  if (e.size() >= 2 && e.back().t_s > e.front().t_s) {
    // Frames per second of the nominal schedule, lost frames included.
    const double slots = static_cast<double>(e.back().sequence - e.front().sequence);
    fps_ = slots / (e.back().t_s - e.front().t_s);
  }
}

bool ImageSequenceSource::next(SourceFrame& frame) {
  const auto& entries = reader_.entries();
  while (next_ < entries.size()) {
    const std::size_t index = next_++;
    if (index > 0) {
      try {
        reader_.read(index, image_);
      } catch (const InputError& e) {
        logf(log_, LogLevel::warning, "image sequence: %s; frame skipped", e.what());
        continue;
      }
    }
    if (static_cast<std::uint32_t>(image_.cols) != format_.width_px ||
        static_cast<std::uint32_t>(image_.rows) != format_.height_px) {
      logf(log_, LogLevel::warning, "image sequence %s: %s is %dx%d, not %ux%u like the first frame; frame skipped",
           reader_.directory().c_str(), entries[index].file.c_str(), image_.cols, image_.rows, format_.width_px,
           format_.height_px);
      continue;
    }
    frame.bytes.resize(static_cast<std::size_t>(format_.width_px) * format_.height_px);
    for (int y = 0; y < image_.rows; ++y) {
      std::memcpy(frame.bytes.data() + static_cast<std::size_t>(y) * format_.width_px, image_.ptr(y), format_.width_px);
    }
    frame.sequence = entries[index].sequence;
    frame.timestamp_us = std::llround(entries[index].t_s * 1e6);
    frame.timestamp_flags = timestamp_flags(TimestampSource::mid_exposure);  // frames.csv's convention
    return true;
  }
  return false;
}

std::string ImageSequenceSource::describe() const {
  return "image sequence " + reader_.directory().string() + " (" + std::to_string(reader_.entries().size()) +
         " frames, " + std::to_string(format_.width_px) + "x" + std::to_string(format_.height_px) + ")";
}

}  // namespace gyrod::capture
