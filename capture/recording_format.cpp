#include "capture/recording_format.hpp"

#include <limits>

#include <zlib.h>

namespace gyrod::capture::recording {

namespace {

void put_i64(std::uint8_t* at, std::int64_t value) {
  const auto v = static_cast<std::uint64_t>(value);
  put_u32(at, static_cast<std::uint32_t>(v));
  put_u32(at + 4, static_cast<std::uint32_t>(v >> 32));
}

std::int64_t get_i64(const std::uint8_t* at) {
  const std::uint64_t v = get_u32(at) | (static_cast<std::uint64_t>(get_u32(at + 4)) << 32);
  return static_cast<std::int64_t>(v);
}

}  // namespace

void put_u32(std::uint8_t* at, std::uint32_t value) {
  at[0] = static_cast<std::uint8_t>(value);
  at[1] = static_cast<std::uint8_t>(value >> 8);
  at[2] = static_cast<std::uint8_t>(value >> 16);
  at[3] = static_cast<std::uint8_t>(value >> 24);
}

std::uint32_t get_u32(const std::uint8_t* at) {
  return static_cast<std::uint32_t>(at[0]) | (static_cast<std::uint32_t>(at[1]) << 8) |
         (static_cast<std::uint32_t>(at[2]) << 16) | (static_cast<std::uint32_t>(at[3]) << 24);
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  std::size_t done = 0;
  while (done < bytes.size()) {  // zlib takes uInt lengths
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(bytes.size() - done, std::numeric_limits<uInt>::max()));
    crc = ::crc32(crc, bytes.data() + done, chunk);
    done += chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

FrameHeaderBytes encode_frame_header(const FrameRecord& r) {
  FrameHeaderBytes b{};
  put_u32(&b[0], kFrameMagic);
  put_u32(&b[4], static_cast<std::uint32_t>(kFrameHeaderBytes));
  put_u32(&b[8], r.fourcc);
  put_u32(&b[12], r.width_px);
  put_u32(&b[16], r.height_px);
  put_u32(&b[20], r.bytes_per_line);
  put_u32(&b[24], r.bytes_used);
  put_u32(&b[28], r.flags);
  put_u32(&b[32], r.device_sequence);
  put_u32(&b[36], 0);  // reserved
  put_i64(&b[40], r.driver_timestamp_sec);
  put_i64(&b[48], r.driver_timestamp_usec);
  put_i64(&b[56], r.sequence);
  put_i64(&b[64], r.timestamp_us);
  put_u32(&b[72], r.payload_crc);
  put_u32(&b[76], crc32(std::span<const std::uint8_t>(b.data(), 76)));
  return b;
}

std::optional<FrameRecord> decode_frame_header(const FrameHeaderBytes& b) {
  if (get_u32(&b[0]) != kFrameMagic || get_u32(&b[4]) != kFrameHeaderBytes) return std::nullopt;
  if (get_u32(&b[76]) != crc32(std::span<const std::uint8_t>(b.data(), 76))) return std::nullopt;
  FrameRecord r;
  r.fourcc = get_u32(&b[8]);
  r.width_px = get_u32(&b[12]);
  r.height_px = get_u32(&b[16]);
  r.bytes_per_line = get_u32(&b[20]);
  r.bytes_used = get_u32(&b[24]);
  r.flags = get_u32(&b[28]);
  r.device_sequence = get_u32(&b[32]);
  r.driver_timestamp_sec = get_i64(&b[40]);
  r.driver_timestamp_usec = get_i64(&b[48]);
  r.sequence = get_i64(&b[56]);
  r.timestamp_us = get_i64(&b[64]);
  r.payload_crc = get_u32(&b[72]);
  return r;
}

}  // namespace gyrod::capture::recording
