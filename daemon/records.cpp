#include "daemon/records.hpp"

#include <algorithm>

namespace gyrod::daemon {

MeasurementId::MeasurementId(std::string_view text) {
  size_ = static_cast<std::uint8_t>(std::min(text.size(), kCapacity));
  std::copy_n(text.data(), size_, chars_.data());
}

void FixedText::assign(std::string_view text) {
  const std::size_t n = std::min(text.size(), chars.size() - 1);
  std::copy_n(text.data(), n, chars.data());
  chars[n] = '\0';
}

const char* to_string(FitState state) {
  switch (state) {
    case FitState::acquiring:
      return "acquiring";
    case FitState::estimating:
      return "estimating";
    case FitState::converged:
      return "converged";
    case FitState::suspect:
      return "suspect";
    case FitState::idle:
      break;
  }
  return "idle";
}

std::optional<FitState> fit_state_from(std::string_view name) {
  for (const auto s :
       {FitState::idle, FitState::acquiring, FitState::estimating, FitState::converged, FitState::suspect}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::end_of_stream:
      return "end-of-stream";
    case EndReason::shutdown:
      return "shutdown";
    case EndReason::source_lost:
      return "source-lost";
    case EndReason::recovered:
      return "recovered";
    case EndReason::stopped:
      break;
  }
  return "stopped";
}

std::optional<EndReason> end_reason_from(std::string_view name) {
  for (const auto r : {EndReason::stopped, EndReason::end_of_stream, EndReason::shutdown, EndReason::source_lost,
                       EndReason::recovered}) {
    if (name == to_string(r)) return r;
  }
  return std::nullopt;
}

void MeasurementMetadata::merge(const MeasurementMetadata& other) {
  if (other.alpha_s_gon) alpha_s_gon = other.alpha_s_gon;
  if (other.z_gon) z_gon = other.z_gon;
  if (other.w1k_rad_s) w1k_rad_s = other.w1k_rad_s;
  notes.insert(notes.end(), other.notes.begin(), other.notes.end());
  readings.insert(readings.end(), other.readings.begin(), other.readings.end());
}

std::string MeasurementMetadata::note_text() const {
  std::string text;
  for (const Note& n : notes) text += (text.empty() ? "" : "; ") + n.text;
  return text;
}

}  // namespace gyrod::daemon
