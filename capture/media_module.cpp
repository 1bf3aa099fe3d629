#include "capture/media_module.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include <dlfcn.h>

#include "codec/image_limits.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

namespace fs = std::filesystem;

namespace {

struct LoadedModule {
  MediaModule* module = nullptr;
  std::string failure;  // why no candidate loaded, one line per place looked
};

// OpenCV's image readers check a file's declared size against these before they
// allocate; they read them once, when libopencv_imgcodecs loads with the module. Set
// here, once, before the dlopen() (an administrator's own setting is kept).
void limit_opencv_image_size() {
  const std::string side = std::to_string(codec::kMaxImageSidePx);
  const std::string pixels = std::to_string(codec::kMaxImagePixels);
  ::setenv("OPENCV_IO_MAX_IMAGE_WIDTH", side.c_str(), 0);
  ::setenv("OPENCV_IO_MAX_IMAGE_HEIGHT", side.c_str(), 0);
  ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", pixels.c_str(), 0);
}

LoadedModule load() {
  LoadedModule loaded;
  limit_opencv_image_size();
  for (const fs::path& directory : media_module_candidates()) {
    const fs::path file = directory / kMediaModuleFile;
    std::error_code error;
    if (!fs::exists(file, error)) {
      loaded.failure += "\n  " + file.string() + ": not there";
      continue;
    }
    // Kept loaded until exit (never dlclose()d): OpenCV and its codecs register
    // destructors and threads that must not outlive their code.
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      loaded.failure += "\n  " + file.string() + ": " + ::dlerror();
      continue;
    }
    using AbiFunction = int (*)();
    using ModuleFunction = MediaModule* (*)();
    auto* abi = reinterpret_cast<AbiFunction>(::dlsym(handle, "gyrod_media_module_abi"));
    auto* entry = reinterpret_cast<ModuleFunction>(::dlsym(handle, "gyrod_media_module"));
    if (abi == nullptr || entry == nullptr) {
      loaded.failure += "\n  " + file.string() + ": not a gyrod media module";
      continue;
    }
    if (abi() != kMediaModuleAbi) {
      loaded.failure += "\n  " + file.string() + ": built for interface " + std::to_string(abi()) + ", gyrod needs " +
                        std::to_string(kMediaModuleAbi) + " (install the module of this build)";
      continue;
    }
    loaded.module = entry();
    return loaded;
  }
  return loaded;
}

}  // namespace

std::vector<fs::path> media_module_candidates() {
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("GYROD_MODULE_DIR"); dir != nullptr && *dir != '\0') candidates.emplace_back(dir);
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  const fs::path build_root = GYROD_BUILD_ROOT;
  if (!error && !build_root.empty()) {
    const auto [end, unused] = std::mismatch(build_root.begin(), build_root.end(), self.begin(), self.end());
    if (end == build_root.end()) candidates.emplace_back(GYROD_BUILD_MODULE_DIR);
  }
  candidates.emplace_back(GYROD_INSTALL_MODULE_DIR);
  return candidates;
}

MediaModule& media_module() {
  static const LoadedModule loaded = load();
  if (loaded.module == nullptr) {
    throw InputError(std::string("this needs gyrod's OpenCV media module (video files; images other than PNG, JPEG "
                                 "and PGM), which is not installed; looked in:") +
                     loaded.failure + "\n  install it with scripts/install-systemd, or set GYROD_MODULE_DIR");
  }
  return *loaded.module;
}

}  // namespace gyrod::capture
