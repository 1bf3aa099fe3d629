#include "capture/recording_writer.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <vector>

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include "capture/recording_format.hpp"
#include "core/error.hpp"

namespace gyrod::capture::recording {

namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// A new file's directory entry is durable only once its directory is synced: without
// this, a power loss can take the whole recording, not only its last frames.
void sync_parent_directory(const std::filesystem::path& file) {
  const std::filesystem::path parent = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const UniqueFd dir(::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!dir.valid() || (::fsync(dir.get()) != 0 && errno != EINVAL)) {  // EINVAL: a filesystem without it
    const int e = errno;
    throw SystemError(
        "cannot sync directory " + parent.string() + " of recording " + file.string() + ": " + std::strerror(e), e);
  }
}

}  // namespace

Writer::Writer(const std::filesystem::path& path, nlohmann::json metadata, double sync_interval_s) : path_(path) {
  fd_.reset(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (!fd_.valid()) {
    const int e = errno;
    if (e == EEXIST) {
      throw InputError(path.string() + " already exists: choose a new file name (a recording is never overwritten)");
    }
    throw SystemError("cannot create recording " + path.string() + ": " + std::strerror(e), e);
  }
  if (sync_interval_s > 0.0) {
    sync_interval_ =
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(sync_interval_s));
  }
  if (!metadata.is_object()) metadata = nlohmann::json::object();
  metadata["format_version"] = kVersion;
  if (!metadata.contains("created_utc")) metadata["created_utc"] = utc_now();
  if (!metadata.contains("software")) metadata["software"] = "gyrod";
  const std::string json = metadata.dump();
  if (json.size() > kMaxJsonBytes) throw InputError("recording metadata is larger than 16 MiB");
  std::vector<std::uint8_t> header(kFileHeaderFixedBytes + json.size() + 4);
  std::memcpy(header.data(), kFileMagic.data(), kFileMagic.size());
  put_u32(&header[8], kVersion);
  put_u32(&header[12], static_cast<std::uint32_t>(json.size()));
  std::memcpy(&header[kFileHeaderFixedBytes], json.data(), json.size());
  put_u32(&header[kFileHeaderFixedBytes + json.size()],
          crc32(std::span<const std::uint8_t>(&header[kFileHeaderFixedBytes], json.size())));
  write_all(header.data(), header.size(), nullptr, 0);
  sync();
  sync_parent_directory(path);
}

Writer::~Writer() {
  if (fd_.valid()) ::fdatasync(fd_.get());
}

void Writer::write_all(const void* first, std::size_t first_bytes, const void* second, std::size_t second_bytes) {
  iovec parts[2] = {{const_cast<void*>(first), first_bytes}, {const_cast<void*>(second), second_bytes}};
  int count = second_bytes > 0 ? 2 : 1;
  iovec* part = parts;
  while (count > 0) {
    const ssize_t n = ::writev(fd_.get(), part, count);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      throw SystemError("cannot append to recording " + path_.string() + ": " + std::strerror(e), e);
    }
    bytes_ += static_cast<std::uint64_t>(n);
    auto done = static_cast<std::size_t>(n);
    while (count > 0 && done >= part->iov_len) {
      done -= part->iov_len;
      ++part;
      --count;
    }
    if (count > 0) {
      part->iov_base = static_cast<std::uint8_t*>(part->iov_base) + done;
      part->iov_len -= done;
    }
  }
}

void Writer::append(const RawBuffer& frame) {
  if (!format_) {
    format_ = frame.format;
  } else if (!(frame.format == *format_)) {
    throw InputError("recording " + path_.string() + ": the camera format changed (" +
                     fourcc_string(frame.format.fourcc) + " " + std::to_string(frame.format.width_px) + "x" +
                     std::to_string(frame.format.height_px) + "); start a new recording");
  }
  if (frame.bytes.size() > kMaxPayloadBytes) {
    throw InputError("recording: a buffer of " + std::to_string(frame.bytes.size()) + " bytes is larger than 64 MiB");
  }
  FrameRecord r;
  r.fourcc = frame.format.fourcc;
  r.width_px = frame.format.width_px;
  r.height_px = frame.format.height_px;
  r.bytes_per_line = frame.format.bytes_per_line;
  r.bytes_used = static_cast<std::uint32_t>(frame.bytes.size());
  r.flags = frame.flags;
  r.device_sequence = frame.device_sequence;
  r.driver_timestamp_sec = frame.driver_timestamp_sec;
  r.driver_timestamp_usec = frame.driver_timestamp_usec;
  r.sequence = frame.sequence;
  r.timestamp_us = frame.timestamp_us;
  r.payload_crc = crc32(frame.bytes);
  const auto header = encode_frame_header(r);
  write_all(header.data(), header.size(), frame.bytes.data(), frame.bytes.size());
  ++frames_;
  if (sync_interval_.count() > 0) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sync_ >= sync_interval_) sync();
  }
}

void Writer::sync() {
  if (::fdatasync(fd_.get()) != 0 && errno != EINVAL) {
    const int e = errno;
    throw SystemError("cannot sync recording " + path_.string() + ": " + std::strerror(e), e);
  }
  last_sync_ = std::chrono::steady_clock::now();
}

}  // namespace gyrod::capture::recording
