#include "tools/gyroctl/frame_image.hpp"

#include <filesystem>
#include <vector>

#include "capture/grey_decoder.hpp"
#include "capture/grey_image_file.hpp"
#include "capture/image_sequence_reader.hpp"
#include "capture/pixel_format.hpp"
#include "capture/recording_reader.hpp"
#include "core/error.hpp"

namespace gyrod::tools::gyroctl {

namespace {

namespace fs = std::filesystem;

LoadedFrame from_sequence(const std::string& path) {
  capture::image_sequence::Reader reader(path);
  if (reader.entries().empty()) throw InputError(path + ": the image sequence has no frames (frames.csv is empty)");
  LoadedFrame out;
  reader.read(0, out.grey);  // throws naming the file
  out.description = "first frame of image sequence " + path + " (" + reader.entries().front().file + ")";
  return out;
}

LoadedFrame from_recording(const std::string& path) {
  capture::recording::Reader reader(path);
  capture::recording::FrameRecord record;
  std::vector<std::uint8_t> payload;
  if (!reader.next(record, payload)) {
    throw InputError(path + ": the recording has no complete frame (" + reader.end_reason() + ")");
  }
  const auto pixel_format = capture::pixel_format_from_fourcc(record.fourcc);
  if (!pixel_format) {
    throw InputError(path + ": its frames are " + capture::fourcc_string(record.fourcc) +
                     ", which gyrod does not decode (GREY, YUYV, MJPG)");
  }
  capture::FrameFormat format;
  format.pixel_format = *pixel_format;
  format.fourcc = record.fourcc;
  format.width_px = record.width_px;
  format.height_px = record.height_px;
  format.bytes_per_line = record.bytes_per_line;
  format.size_image = record.bytes_used;
  capture::GreyDecoder decoder;
  cv::Mat scratch;
  cv::Mat view;
  const capture::DecodeStatus status = decoder.decode(format, payload, scratch, view);
  if (status != capture::DecodeStatus::ok) {
    throw InputError(path + ": its first frame does not decode (" + std::string(capture::to_string(status)) + ")");
  }
  LoadedFrame out;
  out.grey = view.clone();  // the view points into `payload` or `scratch`
  out.description = "first frame of recording " + path + " (seq " + std::to_string(record.sequence) + ", " +
                    capture::fourcc_string(record.fourcc) + ")";
  return out;
}

}  // namespace

LoadedFrame load_first_frame(const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return from_sequence(path);
  if (!fs::exists(path, error)) throw InputError(path + ": no such file or directory");
  if (capture::recording::Reader::is_recording(path)) return from_recording(path);
  LoadedFrame out;
  capture::GreyImageFileReader images;
  images.read(path, out.grey);  // throws naming the file and the formats read
  out.description = "image " + path;
  return out;
}

}  // namespace gyrod::tools::gyroctl
