#include "daemon/snapshot_writer.hpp"

#include <cerrno>
#include <filesystem>

#include <unistd.h>

#include "core/error.hpp"

namespace gyrod::daemon {

SnapshotInfo SnapshotWriter::write(const capture::RawBuffer& raw, const std::string& path) {
  const capture::DecodeStatus status = decoder_.decode(raw.format, raw.bytes, scratch_, grey_);
  if (status != capture::DecodeStatus::ok) {
    throw InputError("snapshot: frame " + std::to_string(raw.sequence) + " does not decode (" +
                     std::string(capture::to_string(status)) + "); ask again");
  }
  const std::filesystem::path target(path);
  // A hidden name in the same directory; link() below makes it appear whole or not at all.
  std::string hidden = target.stem().string();
  hidden.insert(hidden.begin(), '.');
  hidden += ".partial.pgm";
  const std::filesystem::path partial = target.parent_path() / hidden;
  std::error_code ignored;
  std::filesystem::remove(partial, ignored);
  try {
    images_.write(partial, grey_, capture::image_sequence::ImageFormat::pgm);
  } catch (const SystemError& e) {
    std::filesystem::remove(partial, ignored);
    throw SystemError(std::string("snapshot: ") + e.what(), e.error_number());
  }
  // link() never replaces an existing file: snapshots are not overwritten.
  if (::link(partial.c_str(), target.c_str()) != 0) {
    const int e = errno;
    std::filesystem::remove(partial, ignored);
    if (e == EEXIST) throw InputError("snapshot: " + path + " exists: choose another file name");
    throw SystemError("snapshot: cannot create " + path, e);
  }
  std::filesystem::remove(partial, ignored);
  return SnapshotInfo{path, raw.sequence, grey_.cols, grey_.rows, capture::fourcc_string(raw.format.fourcc)};
}

}  // namespace gyrod::daemon
