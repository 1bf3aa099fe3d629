// The image-sequence reader's frames.csv: any text is a list of frames with finite,
// increasing, bounded times, or an InputError naming the line.
#include <cmath>
#include <fstream>
#include <string>

#include <stdlib.h>
#include <unistd.h>

#include "capture/image_sequence_reader.hpp"
#include "core/error.hpp"
#include "tests/fuzz/fuzz_target.hpp"

namespace {

const std::string& sequence_directory() {
  static const std::string dir = [] {
    std::string pattern = "/dev/shm/gyrod-fuzz-sequence.XXXXXX";
    if (::access("/dev/shm", W_OK) != 0) pattern = "/tmp/gyrod-fuzz-sequence.XXXXXX";
    gyrod::fuzz::require(::mkdtemp(pattern.data()) != nullptr, "mkdtemp");
    return pattern;
  }();
  return dir;
}

}  // namespace

GYROD_FUZZ_TARGET(image_sequence_reader) {
  const std::string& dir = sequence_directory();
  {
    std::ofstream csv(dir + "/frames.csv", std::ios::binary | std::ios::trunc);
    csv.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const gyrod::capture::image_sequence::Reader reader(dir);
    double last = -INFINITY;
    for (const auto& e : reader.entries()) {
      gyrod::fuzz::require(std::isfinite(e.t_s) && e.t_s > last, "times that do not increase");
      gyrod::fuzz::require(std::abs(e.t_s) <= gyrod::capture::image_sequence::Reader::kMaxAbsTime_s,
                           "a time beyond the bound");
      last = e.t_s;
    }
  } catch (const gyrod::InputError&) {
  }
  return 0;
}
