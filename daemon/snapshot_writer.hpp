#pragma once
// One captured frame as an 8-bit PGM file (gyrod's SNAPSHOT request, for `gyroctl
// calibrate-scale --live`): decoded to grey as the pipeline decodes it (GREY as is,
// YUYV luma, MJPEG luma), written under a temporary name and renamed, so a reader never
// sees half a file. Runs on the recorder's thread, never on the processing thread.

#include <cstdint>
#include <string>

#include <opencv2/core/mat.hpp>

#include "capture/grey_decoder.hpp"
#include "capture/grey_image_file.hpp"
#include "capture/raw_buffer.hpp"

namespace gyrod::daemon {

struct SnapshotInfo {
  std::string path;
  std::int64_t sequence = 0;  ///< the frame's sequence number (as in FRAME `seq`)
  int width_px = 0;
  int height_px = 0;
  std::string source_format;  ///< the captured fourcc, e.g. "MJPG"
};

class SnapshotWriter {
 public:
  /// Writes `raw` to `path` (an existing file is an InputError: snapshots are never
  /// overwritten). Throws InputError (a frame that does not decode) or SystemError.
  SnapshotInfo write(const capture::RawBuffer& raw, const std::string& path);

 private:
  capture::GreyDecoder decoder_;
  cv::Mat scratch_;
  cv::Mat grey_;
  capture::GreyImageFileWriter images_;
};

}  // namespace gyrod::daemon
