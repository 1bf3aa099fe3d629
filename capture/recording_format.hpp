#pragma once
// The native recording format (docs/recording-format.md): a file header with JSON
// metadata, then one record per frame (80-byte little-endian header + the payload as
// the driver delivered it), each protected by CRC-32 so a file cut short or torn by a
// power loss reads back up to its last complete frame.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace gyrod::capture::recording {

inline constexpr std::array<std::uint8_t, 8> kFileMagic = {'G', 'Y', 'R', 'O', 'D', 'R', 'E', 'C'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::size_t kFileHeaderFixedBytes = 16;  ///< magic, version, JSON length; then JSON, then its CRC
inline constexpr std::uint32_t kMaxJsonBytes = 16U << 20;
inline constexpr std::uint32_t kFrameMagic = 0x4D524647;  ///< "GFRM" as little-endian bytes
inline constexpr std::size_t kFrameHeaderBytes = 80;
inline constexpr std::uint32_t kMaxPayloadBytes = 64U << 20;

struct FrameRecord {
  std::uint32_t fourcc = 0;
  std::uint32_t width_px = 0;
  std::uint32_t height_px = 0;
  std::uint32_t bytes_per_line = 0;
  std::uint32_t bytes_used = 0;       ///< payload length
  std::uint32_t flags = 0;            ///< v4l2_buffer.flags
  std::uint32_t device_sequence = 0;  ///< v4l2_buffer.sequence
  std::int64_t driver_timestamp_sec = 0;
  std::int64_t driver_timestamp_usec = 0;
  std::int64_t sequence = 0;      ///< the pipeline's rebased sequence number
  std::int64_t timestamp_us = 0;  ///< the pipeline's timestamp
  std::uint32_t payload_crc = 0;
};

using FrameHeaderBytes = std::array<std::uint8_t, kFrameHeaderBytes>;

[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes);

/// Serialises `record` (payload_crc already set) and appends the header's own CRC.
[[nodiscard]] FrameHeaderBytes encode_frame_header(const FrameRecord& record);

/// nullopt if the magic, header size or header CRC is wrong.
[[nodiscard]] std::optional<FrameRecord> decode_frame_header(const FrameHeaderBytes& bytes);

void put_u32(std::uint8_t* at, std::uint32_t value);
[[nodiscard]] std::uint32_t get_u32(const std::uint8_t* at);

}  // namespace gyrod::capture::recording
