#include "codec/exif_orientation.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include <libexif/exif-data.h>
#include <opencv2/core.hpp>

namespace gyrod::codec {

namespace {

struct ExifDataUnref {
  void operator()(ExifData* data) const { exif_data_unref(data); }
};

// Most frames carry no Exif at all: look for the APP1 "Exif" segment before asking libexif.
bool has_exif_segment(std::span<const std::uint8_t> jpeg) {
  static constexpr std::uint8_t kExif[] = {'E', 'x', 'i', 'f', 0, 0};
  const std::size_t limit = std::min<std::size_t>(jpeg.size(), 1U << 16U);
  const auto* first = jpeg.data();
  return std::search(first, first + limit, std::begin(kExif), std::end(kExif)) != first + limit;
}

}  // namespace

int exif_orientation(std::span<const std::uint8_t> jpeg) {
  if (!has_exif_segment(jpeg) || jpeg.size() > std::numeric_limits<unsigned int>::max()) return 1;
  const std::unique_ptr<ExifData, ExifDataUnref> data(
      exif_data_new_from_data(jpeg.data(), static_cast<unsigned int>(jpeg.size())));
  if (!data) return 1;
  ExifEntry* entry = exif_data_get_entry(data.get(), EXIF_TAG_ORIENTATION);
  if (entry == nullptr || entry->format != EXIF_FORMAT_SHORT || entry->components < 1 || entry->size < 2) return 1;
  const int orientation = exif_get_short(entry->data, exif_data_get_byte_order(data.get()));
  return orientation >= 1 && orientation <= 8 ? orientation : 1;
}

void apply_exif_orientation(int orientation, cv::Mat& image) {
  cv::Mat turned;
  switch (orientation) {
    case 2:  // mirrored
      cv::flip(image, turned, 1);
      break;
    case 3:  // upside down
      cv::flip(image, turned, -1);
      break;
    case 4:  // mirrored upside down
      cv::flip(image, turned, 0);
      break;
    case 5:  // mirrored, turned 90 degrees
      cv::transpose(image, turned);
      break;
    case 6:  // turned 90 degrees clockwise to be upright
      cv::transpose(image, turned);
      cv::flip(turned, turned, 1);
      break;
    case 7:
      cv::transpose(image, turned);
      cv::flip(turned, turned, -1);
      break;
    case 8:  // turned 90 degrees anticlockwise to be upright
      cv::transpose(image, turned);
      cv::flip(turned, turned, 0);
      break;
    default:
      return;
  }
  image = turned;
}

}  // namespace gyrod::codec
