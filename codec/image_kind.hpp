#pragma once
// What an image file holds, told by its first bytes (names lie: phones and scripts
// write ".jpg" files that are PNGs and the reverse).

#include <cstdint>
#include <span>

namespace gyrod::codec {

enum class ImageKind { png, jpeg, pnm, other };

[[nodiscard]] ImageKind image_kind(std::span<const std::uint8_t> bytes);
[[nodiscard]] const char* to_string(ImageKind kind);

}  // namespace gyrod::codec
