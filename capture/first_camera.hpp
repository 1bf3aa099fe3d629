#pragma once
// "v4l2:auto": the first camera of the box, so that the packaged config works on any
// box without the admin looking up the camera's name first.

#include <filesystem>
#include <string>

namespace gyrod::capture {

/// The device a `v4l2:auto` source opens: the first entry (by name) of `by_id_dir` whose
/// name ends in "-video-index0" (a camera's capture node, not its metadata node), else
/// the first entry at all, else `fallback` (`/dev/video0`) when the directory is absent or
/// empty. udev names the by-id links after vendor, model and serial, so the name found
/// stays the same camera across reboots and replugs.
[[nodiscard]] std::string first_camera_path(const std::filesystem::path& by_id_dir = "/dev/v4l/by-id",
                                            const std::string& fallback = "/dev/video0");

}  // namespace gyrod::capture
