#include "core/readout/readout_status.hpp"

#include <array>

namespace gyrod::core::readout {

std::string_view name(ReadoutStatus status) {
  switch (status) {
    case ReadoutStatus::ok:
      return "ok";
    case ReadoutStatus::empty_frame:
      return "empty_frame";
    case ReadoutStatus::wrong_type:
      return "wrong_type";
    case ReadoutStatus::wrong_size:
      return "wrong_size";
    case ReadoutStatus::too_dark:
      return "too_dark";
    case ReadoutStatus::saturated:
      return "saturated";
    case ReadoutStatus::no_pointer:
      return "no_pointer";
    case ReadoutStatus::pointer_at_edge:
      return "pointer_at_edge";
    case ReadoutStatus::low_confidence:
      return "low_confidence";
    case ReadoutStatus::no_scale:
      return "no_scale";
  }
  return "unknown";
}

std::string_view describe(ReadoutStatus status) {
  switch (status) {
    case ReadoutStatus::ok:
      return "pointer read";
    case ReadoutStatus::empty_frame:
      return "the frame has no pixels";
    case ReadoutStatus::wrong_type:
      return "the frame is not 8-bit grey (CV_8UC1): decode to grey first";
    case ReadoutStatus::wrong_size:
      return "the frame's size differs from the configured or first frame's size, or the pointer rows lie outside it";
    case ReadoutStatus::too_dark:
      return "the image is too dark to read: check the display's light and the exposure";
    case ReadoutStatus::saturated:
      return "the image is saturated where the pointer is read: lower the exposure or gain";
    case ReadoutStatus::no_pointer:
      return "no pointer in the pointer rows: check [pointer] rows and polarity";
    case ReadoutStatus::pointer_at_edge:
      return "the pointer is at the edge of the readable columns";
    case ReadoutStatus::low_confidence:
      return "a pointer-like line was found but failed a confidence check";
    case ReadoutStatus::no_scale:
      return "the pointer was found but the tick scale cannot convert it yet (learning the ticks, or they do not "
             "match their reference in this frame)";
  }
  return "unknown status";
}

std::string_view name(ReadoutMode mode) {
  switch (mode) {
    case ReadoutMode::none:
      return "none";
    case ReadoutMode::acquired:
      return "acquired";
    case ReadoutMode::tracked:
      return "tracked";
    case ReadoutMode::reacquired:
      return "reacquired";
  }
  return "unknown";
}

std::string_view name(FitGround ground) {
  switch (ground) {
    case FitGround::none:
      return "none";
    case FitGround::flat:
      return "flat";
    case FitGround::tick_masked:
      return "tick_masked";
    case FitGround::tick_free_rows:
      return "tick_free_rows";
    case FitGround::learned:
      return "learned";
  }
  return "unknown";
}

std::size_t format_confidence_flags(std::uint32_t flags, char* out, std::size_t size) {
  static constexpr std::array<std::string_view, 7> kNames = {"weak_match", "low_contrast", "bad_width",    "poor_fit",
                                                             "imprecise",  "ambiguous",    "not_converged"};
  std::size_t length = 0;
  if (size == 0) {
    return 0;
  }
  out[0] = '\0';
  for (std::size_t bit = 0; bit < kNames.size(); ++bit) {
    if ((flags & (1U << bit)) == 0) {
      continue;
    }
    const std::string_view item = kNames[bit];
    const std::size_t needed = item.size() + (length > 0 ? 1 : 0);
    if (length + needed + 1 > size) {
      break;
    }
    if (length > 0) {
      out[length++] = ',';
    }
    item.copy(out + length, item.size());
    length += item.size();
    out[length] = '\0';
  }
  return length;
}

}  // namespace gyrod::core::readout
