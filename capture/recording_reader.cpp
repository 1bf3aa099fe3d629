#include "capture/recording_reader.hpp"

#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace gyrod::capture::recording {

bool Reader::is_recording(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return false;
  std::array<std::uint8_t, 8> magic{};
  return std::fread(magic.data(), 1, magic.size(), f.get()) == magic.size() && magic == kFileMagic;
}

Reader::Reader(const std::filesystem::path& path) : path_(path) {
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_) {
    const int e = errno;
    throw InputError("cannot open recording " + path.string() + ": " + std::strerror(e));
  }
  std::array<std::uint8_t, kFileHeaderFixedBytes> fixed{};
  if (std::fread(fixed.data(), 1, fixed.size(), file_.get()) != fixed.size() ||
      !std::equal(kFileMagic.begin(), kFileMagic.end(), fixed.begin())) {
    throw InputError(path.string() + " is not a gyrod recording (no GYRODREC header)");
  }
  const std::uint32_t version = get_u32(&fixed[8]);
  if (version != kVersion) {
    throw InputError(path.string() + ": recording format version " + std::to_string(version) +
                     " is not supported (this gyrod reads version " + std::to_string(kVersion) + ")");
  }
  const std::uint32_t json_bytes = get_u32(&fixed[12]);
  if (json_bytes > kMaxJsonBytes) throw InputError(path.string() + ": damaged recording header (metadata length)");
  std::vector<std::uint8_t> json(json_bytes + 4U);
  if (std::fread(json.data(), 1, json.size(), file_.get()) != json.size() ||
      get_u32(&json[json_bytes]) != crc32(std::span<const std::uint8_t>(json.data(), json_bytes))) {
    throw InputError(path.string() + ": damaged recording header (metadata CRC)");
  }
  metadata_ = nlohmann::json::parse(json.begin(), json.begin() + json_bytes, nullptr, false);
  if (metadata_.is_discarded()) throw InputError(path.string() + ": recording metadata is not valid JSON");
  offset_ = kFileHeaderFixedBytes + json.size();
}

void Reader::stop(End end, std::string reason) {
  end_ = end;
  end_reason_ = std::move(reason);
}

bool Reader::next(FrameRecord& record, std::vector<std::uint8_t>& payload) {
  if (end_ != End::not_yet) return false;
  FrameHeaderBytes header{};
  const std::size_t got = std::fread(header.data(), 1, header.size(), file_.get());
  if (got == 0) {
    stop(End::clean, "end of file after " + std::to_string(frames_) + " frames");
    return false;
  }
  const std::string where = " at byte " + std::to_string(offset_) + " (after " + std::to_string(frames_) + " frames)";
  if (got < header.size()) {
    stop(End::truncated, "record header cut short" + where);
    return false;
  }
  const auto decoded = decode_frame_header(header);
  if (!decoded) {
    stop(End::damaged, "damaged record header" + where);
    return false;
  }
  if (decoded->bytes_used > kMaxPayloadBytes) {
    stop(End::damaged, "implausible payload length" + where);
    return false;
  }
  payload.resize(decoded->bytes_used);
  if (std::fread(payload.data(), 1, payload.size(), file_.get()) != payload.size()) {
    stop(End::truncated, "payload cut short" + where);
    return false;
  }
  if (crc32(payload) != decoded->payload_crc) {
    stop(End::damaged, "payload CRC mismatch" + where);
    return false;
  }
  record = *decoded;
  offset_ += header.size() + payload.size();
  ++frames_;
  return true;
}

}  // namespace gyrod::capture::recording
