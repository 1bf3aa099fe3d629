#pragma once
// Copies a string into one of V4L2's fixed-size, NUL-terminated name fields.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>

namespace gyrod::capture {

template <typename Char, std::size_t N>
void copy_fixed_string(Char (&to)[N], const std::string& from) {
  std::memset(to, 0, N);
  std::memcpy(to, from.data(), std::min(from.size(), N - 1));
}

}  // namespace gyrod::capture
