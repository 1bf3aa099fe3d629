#include "capture/first_camera.hpp"

#include <algorithm>
#include <system_error>
#include <vector>

namespace gyrod::capture {

namespace {

bool is_capture_node(const std::string& name) {
  constexpr std::string_view kSuffix = "-video-index0";
  return name.size() >= kSuffix.size() && name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0;
}

}  // namespace

std::string first_camera_path(const std::filesystem::path& by_id_dir, const std::string& fallback) {
  std::error_code ec;
  std::vector<std::string> names;
  // An absent or unreadable directory is the ordinary "no by-id camera": fall back.
  for (std::filesystem::directory_iterator it(by_id_dir, ec), end; !ec && it != end; it.increment(ec)) {
    names.push_back(it->path().filename().string());
  }
  if (names.empty()) return fallback;
  std::sort(names.begin(), names.end());
  const auto capture_node = std::find_if(names.begin(), names.end(), is_capture_node);
  return (by_id_dir / (capture_node != names.end() ? *capture_node : names.front())).string();
}

}  // namespace gyrod::capture
