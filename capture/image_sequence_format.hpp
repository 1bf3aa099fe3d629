#pragma once
// The image-sequence directory: the interchange format for recordings made by the
// simulator, by phones and by other cameras (docs/image-sequence.md):
//   DIR/frames.csv   header "file,t"; one row per frame; t in seconds from the first frame
//   DIR/000000.png   frames as PNG, JPEG or PGM, named in frames.csv (relative to DIR)
// Readers accept anything listed in frames.csv; writers name files by sequence number.

#include <string_view>

namespace gyrod::capture::image_sequence {

inline constexpr std::string_view kFramesFile = "frames.csv";
inline constexpr std::string_view kFramesHeader = "file,t";

enum class ImageFormat { png, jpeg, pgm };

}  // namespace gyrod::capture::image_sequence
