#pragma once
// The socket protocol's version (docs/protocol.md). proto_major changes when a client
// written for the previous version could misread a record (a field changes meaning or
// unit, a record disappears); proto_minor when records or fields are added.

#include <string_view>

namespace gyrod::daemon {

inline constexpr int kProtoMajor = 1;
inline constexpr int kProtoMinor = 3;  // 1: RECORD, SNAPSHOT; tags on STATUS and VERSION replies
// 2: READING; EXPORT ids, allow_mixed_scale, marked, skipped, notes; notes with their times;
//    results carry their context (latitude, scale, source) and the readings fit; HISTORY, JOURNAL
// 3: TARGET; STATUS total_station, total_station_reason, total_station_instrument, total_station_sigma
inline constexpr std::string_view kRelease = GYROD_VERSION;

}  // namespace gyrod::daemon
