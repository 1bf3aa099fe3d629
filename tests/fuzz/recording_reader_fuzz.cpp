// The native recording reader and the replay source on top of it: any file reads up
// to its last good frame or is refused with an InputError; a replayed format is one
// a device can hold.
#include <string>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

#include "capture/recording_reader.hpp"
#include "capture/recording_source.hpp"
#include "core/error.hpp"
#include "tests/fuzz/fuzz_target.hpp"

namespace {

// The input as a file (a memfd: no disk), reused from one input to the next.
const std::string& recording_file(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("gyrod-fuzz-recording", MFD_CLOEXEC);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  gyrod::fuzz::require(fd >= 0, "memfd_create");
  gyrod::fuzz::require(::ftruncate(fd, 0) == 0, "ftruncate");
  gyrod::fuzz::require(size == 0 || ::pwrite(fd, data, size, 0) == static_cast<ssize_t>(size), "pwrite");
  return path;
}

}  // namespace

GYROD_FUZZ_TARGET(recording_reader) {
  const std::string& path = recording_file(data, size);
  try {
    gyrod::capture::recording::Reader reader(path);
    gyrod::capture::recording::FrameRecord record;
    std::vector<std::uint8_t> payload;
    for (int i = 0; i < 64 && reader.next(record, payload); ++i) {
      gyrod::fuzz::require(payload.size() <= gyrod::capture::recording::kMaxPayloadBytes, "a payload beyond the limit");
    }
  } catch (const gyrod::InputError&) {
  }
  try {
    gyrod::capture::RecordingSource source(path, {});
    const gyrod::capture::FrameFormat format = source.format();
    gyrod::fuzz::require(format.size_image > 0 && format.size_image <= gyrod::capture::kMaxFrameBytes,
                         "a replay buffer size that is none");
    gyrod::capture::SourceFrame frame;
    for (int i = 0; i < 64 && source.next(frame); ++i) {
      gyrod::fuzz::require(frame.bytes.size() <= format.size_image, "a frame larger than its buffers");
    }
  } catch (const gyrod::InputError&) {
  }
  return 0;
}
