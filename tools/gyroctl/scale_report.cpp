#include "tools/gyroctl/scale_report.hpp"

#include <cstdio>
#include <string_view>

namespace gyrod::tools::gyroctl {

namespace {

std::string format(const char* pattern, double a) {
  char text[128];
  std::snprintf(text, sizeof text, pattern, a);
  return text;
}

std::string_view zero_source_words(core::readout::ZeroSource source) {
  switch (source) {
    case core::readout::ZeroSource::hint:
      return "the long tick nearest --zero-hint";
    case core::readout::ZeroSource::labels:
      return "the labels (the one-digit 0 between the 5s)";
    case core::readout::ZeroSource::image_centre:
      break;
  }
  return "the long tick nearest the image centre (not identified: check it, or give --zero-hint)";
}

}  // namespace

std::string scale_report(const core::readout::ScaleCalibration& cal, const std::string& source, int width_px,
                         int height_px) {
  std::string out;
  out += "# gyroctl calibrate-scale: " + source + " (" + std::to_string(width_px) + "x" + std::to_string(height_px) +
         ")\n";
  out += "# " + std::to_string(cal.ticks_found) + " ticks found, " + std::to_string(cal.ticks_used) +
         " used; residuals RMS " + format("%.4f", cal.residual_rms_px) + " px, max " +
         format("%.4f", cal.residual_max_px) + " px\n";
  out += "# zero: " + std::string(zero_source_words(cal.zero_source)) + "\n";
  out += "[scale]\n";
  out += "zero_px = " + format("%.4f", cal.scale.zero_px) + "        # px, ± " + format("%.4f", cal.zero_sd_px) + "\n";
  out += "px_per_incr = " + format("%.5f", cal.scale.px_per_incr) + "   # px per increment, ± " +
         format("%.5f", cal.pitch_sd_px) + "\n";
  out += "sign = " + std::to_string(cal.scale.sign) +
         "                # NOT measured: 1 if the numbers grow to the right in the image, -1 to the left\n";
  out += "\n# readout hints (docs/readout.md; not config keys):\n";
  out += "#   ticks measured in rows [" + std::to_string(cal.tick_rows.begin) + ", " +
         std::to_string(cal.tick_rows.end) + "); tick sigma " + format("%.2f", cal.tick_sigma_px) +
         " px; suggested tick_mask_half_width_px " + format("%.2f", cal.suggested_mask_half_width_px) + "\n";
  out += "\nticks (index from zero, fitted column, residual from the scale):\n";
  out += "   index     x [px]   residual [px]\n";
  for (const auto& t : cal.ticks) {
    char line[128];
    std::snprintf(line, sizeof line, "  %6d  %9.3f   %+9.4f%s\n", t.index, t.x_px, t.residual_px,
                  t.used ? "" : "   (outlier, not used)");
    out += line;
  }
  out += "\nnotes:\n";
  for (const auto& note : cal.notes) out += "  - " + note + "\n";
  out +=
      "  - the sign cannot be seen in the image (the labels read |k| on both sides of zero): give --sign -1 if\n"
      "    the numbers grow to the left; a wrong sign mirrors every reading about zero\n";
  return out;
}

nlohmann::json scale_report_json(const core::readout::ScaleCalibration& cal, const std::string& source) {
  nlohmann::json ticks = nlohmann::json::array();
  for (const auto& t : cal.ticks) {
    ticks.push_back({{"index", t.index},
                     {"x_px", t.x_px},
                     {"sd_px", t.sd_px},
                     {"width_px", t.width_px},
                     {"residual_px", t.residual_px},
                     {"used", t.used}});
  }
  return {{"source", source},
          {"scale", {{"zero_px", cal.scale.zero_px}, {"px_per_incr", cal.scale.px_per_incr}, {"sign", cal.scale.sign}}},
          {"zero_sd_px", cal.zero_sd_px},
          {"pitch_sd_px", cal.pitch_sd_px},
          {"zero_source", std::string(core::readout::name(cal.zero_source))},
          {"tick_rows", {cal.tick_rows.begin, cal.tick_rows.end}},
          {"ticks_found", cal.ticks_found},
          {"ticks_used", cal.ticks_used},
          {"residual_rms_px", cal.residual_rms_px},
          {"residual_max_px", cal.residual_max_px},
          {"tick_sigma_px", cal.tick_sigma_px},
          {"suggested_mask_half_width_px", cal.suggested_mask_half_width_px},
          {"ticks", ticks},
          {"notes", cal.notes}};
}

}  // namespace gyrod::tools::gyroctl
