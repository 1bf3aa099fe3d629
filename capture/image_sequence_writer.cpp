#include "capture/image_sequence_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace gyrod::capture::image_sequence {

namespace fs = std::filesystem;

Writer::Writer(fs::path directory, ImageFormat format, int jpeg_quality)
    : directory_(std::move(directory)), format_(format), jpeg_quality_(jpeg_quality) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) {
    throw SystemError("cannot create image-sequence directory " + directory_.string() + ": " + ec.message(),
                      ec.value());
  }
  const fs::path csv = directory_ / kFramesFile;
  if (fs::exists(csv)) {
    throw InputError(csv.string() +
                     " already exists: choose an empty directory (an earlier recording is never "
                     "overwritten)");
  }
  if (format_ == ImageFormat::jpeg && (jpeg_quality < 1 || jpeg_quality > 100)) {
    throw InputError("JPEG quality must be 1..100, not " + std::to_string(jpeg_quality));
  }
  frames_csv_.open(csv, std::ios::out | std::ios::trunc);
  if (!frames_csv_) {
    throw SystemError("cannot create " + csv.string() + ": " + std::strerror(errno), errno);
  }
  frames_csv_ << kFramesHeader << '\n';
  frames_csv_.flush();
}

std::string Writer::file_name(std::int64_t sequence) const {
  const char* extension = format_ == ImageFormat::png ? "png" : format_ == ImageFormat::jpeg ? "jpg" : "pgm";
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.%s", static_cast<long long>(sequence), extension);
  return name;
}

std::string Writer::write(const cv::Mat& grey, std::int64_t sequence, double t_s) {
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw InputError("image-sequence writer takes 8-bit grey frames (CV_8UC1)");
  }
  const std::string name = file_name(sequence);
  const fs::path path = directory_ / name;
  images_.write(path, grey, format_, jpeg_quality_);
  char row[96];
  std::snprintf(row, sizeof row, "%s,%.6f\n", name.c_str(), t_s);
  frames_csv_ << row;
  frames_csv_.flush();
  if (!frames_csv_) {
    throw SystemError("cannot append to " + (directory_ / kFramesFile).string(), errno);
  }
  ++frames_written_;
  return name;
}

}  // namespace gyrod::capture::image_sequence
