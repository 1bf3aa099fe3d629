#pragma once
// The per-frame outcome of the pointer readout: a status with a reason (never an
// exception: a frame without a readable pointer is an expected event), how the pointer
// was found, and which confidence checks failed.

#include <cstdint>
#include <string_view>

namespace gyrod::core::readout {

enum class ReadoutStatus : std::uint8_t {
  ok,               ///< a position with its sigma
  empty_frame,      ///< no pixels (null or zero-sized image)
  wrong_type,       ///< not 8-bit single-channel (CV_8UC1)
  wrong_size,       ///< does not match the configured or first frame's size, or misses the pointer rows
  too_dark,         ///< the scale's ground (dark polarity) or the pointer (bright polarity) is too dim
  saturated,        ///< clipped at 255 where the pointer is read
  no_pointer,       ///< nothing in the pointer rows looks like the pointer
  pointer_at_edge,  ///< the pointer is too close to the image's or the usable columns' edge to be fitted
  low_confidence,   ///< a pointer-like line was found, but a confidence check failed (see flags)
  no_scale,  ///< the pointer was found, but the tick scale cannot convert it in this frame (see the scale's reason)
};

/// Short machine name ("ok", "empty_frame", ...), stable for logs and the socket.
[[nodiscard]] std::string_view name(ReadoutStatus status);
/// One sentence a surveyor or admin can act on.
[[nodiscard]] std::string_view describe(ReadoutStatus status);

/// How this frame's pointer was found.
enum class ReadoutMode : std::uint8_t {
  none,        ///< no search ran (bad frame)
  acquired,    ///< full-width search (first frame, or after a frame without a pointer)
  tracked,     ///< search in a small window around the previous position
  reacquired,  ///< tracking failed in this frame; a full-width search followed
};

[[nodiscard]] std::string_view name(ReadoutMode mode);

/// What the sub-pixel fit took as the ground under the pointer.
enum class FitGround : std::uint8_t {
  none,            ///< no fit
  flat,            ///< a linear ground (no ticks in the pointer rows)
  tick_masked,     ///< a linear ground, tick columns left out
  tick_free_rows,  ///< a linear ground in the pointer rows that show no ticks
  learned,         ///< the learned static background of the pointer rows, divided out
};

inline constexpr int kFitGroundCount = 5;

[[nodiscard]] std::string_view name(FitGround ground);

/// Bits of PointerReading::confidence_flags: the checks that failed.
namespace confidence {
inline constexpr std::uint32_t weak_match = 1U << 0;     ///< template correlation below min_match_score
inline constexpr std::uint32_t low_contrast = 1U << 1;   ///< fitted depth below min_contrast_dn
inline constexpr std::uint32_t bad_width = 1U << 2;      ///< fitted sigma outside [min_width_px, max_width_px]
inline constexpr std::uint32_t poor_fit = 1U << 3;       ///< residual RMS above max_fit_rms_ratio x contrast
inline constexpr std::uint32_t imprecise = 1U << 4;      ///< position sigma above max_sigma_px
inline constexpr std::uint32_t ambiguous = 1U << 5;      ///< a second line of similar contrast in the rows
inline constexpr std::uint32_t not_converged = 1U << 6;  ///< the least-squares fit did not converge
}  // namespace confidence

/// Comma-separated names of the set bits ("weak_match,poor_fit"); "" for none.
/// Writes into `out` (at most `size` bytes incl. the terminating zero); returns the length.
std::size_t format_confidence_flags(std::uint32_t flags, char* out, std::size_t size);

}  // namespace gyrod::core::readout
