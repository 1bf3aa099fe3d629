#pragma once
// Reads an image-sequence directory (docs/image-sequence.md): frames.csv strictly
// (header "file,t", increasing times), frames as 8-bit grey on demand.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "capture/grey_image_file.hpp"

namespace gyrod::capture::image_sequence {

struct Entry {
  std::string file;           ///< relative to the directory, as in frames.csv
  double t_s = 0.0;           ///< as in frames.csv
  std::int64_t sequence = 0;  ///< the number in the file name if every name is one (gyrosim), else the row index
};

class Reader {
 public:
  /// Parses DIR/frames.csv. Throws InputError naming the file, line and problem.
  explicit Reader(std::filesystem::path directory);

  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  /// True if sequence numbers come from the file names (so lost frames show as gaps).
  [[nodiscard]] bool numbered_by_file_name() const { return numbered_by_file_name_; }

  /// Reads entry `index` as 8-bit grey (colour is converted). Throws InputError naming
  /// the file and what is wrong with it (a size other than expect_size()'s is refused
  /// before it is decoded); std::out_of_range for an index past the end.
  void read(std::size_t index, cv::Mat& grey);
  /// Every frame from now on must have this size (the first frame's).
  void expect_size(std::uint32_t width_px, std::uint32_t height_px) { limits_ = {width_px, height_px}; }

  /// The largest |t| a frames.csv may hold: any two times then differ by an exact
  /// number of microseconds (capture/timestamp_guard.hpp).
  static constexpr double kMaxAbsTime_s = 9.0e9;

 private:
  std::filesystem::path directory_;
  std::vector<Entry> entries_;
  bool numbered_by_file_name_ = false;
  GreyImageFileReader images_;
  codec::ImageLimits limits_;
};

}  // namespace gyrod::capture::image_sequence
