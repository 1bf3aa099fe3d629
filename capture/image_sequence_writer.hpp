#pragma once
// Writes an image-sequence directory (capture/image_sequence_format.hpp), frame by
// frame: frames.csv is appended and flushed per frame so a run cut short leaves a
// readable directory up to its last frame.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "capture/grey_image_file.hpp"
#include "capture/image_sequence_format.hpp"

namespace gyrod::capture::image_sequence {

class Writer {
 public:
  /// Creates `directory` if needed. Refuses (InputError) a directory that already holds
  /// a frames.csv, so an earlier recording is never overwritten by accident.
  Writer(std::filesystem::path directory, ImageFormat format, int jpeg_quality = 95);

  /// Writes `grey` (CV_8UC1) as frame `sequence` taken at `t_s`; returns the file name.
  std::string write(const cv::Mat& grey, std::int64_t sequence, double t_s);

  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  [[nodiscard]] std::int64_t frames_written() const { return frames_written_; }

  /// File name used for frame `sequence` ("000123.png").
  [[nodiscard]] std::string file_name(std::int64_t sequence) const;

 private:
  std::filesystem::path directory_;
  ImageFormat format_;
  int jpeg_quality_;
  GreyImageFileWriter images_;
  std::ofstream frames_csv_;
  std::int64_t frames_written_ = 0;
};

}  // namespace gyrod::capture::image_sequence
