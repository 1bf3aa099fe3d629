// Config validation names the TOML key; the parsers accept exactly the documented words.
#include "core/readout/readout_config.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/readout/readout_status.hpp"

namespace gyrod::core::readout {
namespace {

// Runs validate() and returns the InputError's message ("" if it passed).
std::string error_of(const ReadoutConfig& c) {
  try {
    validate(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadoutConfig, DefaultsAreValid) {
  EXPECT_EQ(error_of(ReadoutConfig{}), "");
}

TEST(ReadoutConfig, EachBadFieldIsNamedByItsKey) {
  struct Case {
    const char* key;
    void (*spoil)(ReadoutConfig&);
  };
  const Case cases[] = {
      {"scale.zero_px", [](ReadoutConfig& c) { c.scale.zero_px = std::nan(""); }},
      {"scale.px_per_incr", [](ReadoutConfig& c) { c.scale.px_per_incr = 0.5; }},
      {"scale.sign", [](ReadoutConfig& c) { c.scale.sign = 0; }},
      {"pointer.rows",
       [](ReadoutConfig& c) {
         c.pointer_rows = {100, 100};
       }},
      {"pointer.rows",
       [](ReadoutConfig& c) {
         c.pointer_rows = {-1, 10};
       }},
      {"pointer.rows",
       [](ReadoutConfig& c) {
         c.image_height_px = 300;
         c.pointer_rows = {250, 330};
       }},
      {"pointer.columns",
       [](ReadoutConfig& c) {
         c.pointer_columns = {10, 12};
       }},
      {"pointer.columns",
       [](ReadoutConfig& c) {
         c.pointer_columns = {400, 100};  // inverted: not "empty, the full width"
       }},
      {"pointer.sigma_px", [](ReadoutConfig& c) { c.tuning.pointer_sigma_px = 0.1; }},
      {"pointer.track_half_width_px", [](ReadoutConfig& c) { c.tuning.track_half_width_px = 1; }},
      {"pointer.min_match_score", [](ReadoutConfig& c) { c.tuning.min_match_score = 1.5; }},
      {"pointer.min_contrast_dn", [](ReadoutConfig& c) { c.tuning.min_contrast_dn = 0.0; }},
      {"pointer.max_fit_rms_ratio", [](ReadoutConfig& c) { c.tuning.max_fit_rms_ratio = 0.0; }},
      {"pointer.max_sigma_px", [](ReadoutConfig& c) { c.tuning.max_sigma_px = -1.0; }},
      {"pointer.min_width_px", [](ReadoutConfig& c) { c.tuning.max_width_px = 0.2; }},
      {"pointer.too_dark_dn", [](ReadoutConfig& c) { c.tuning.too_dark_dn = 300.0; }},
      {"pointer.max_saturated_fraction", [](ReadoutConfig& c) { c.tuning.max_saturated_fraction = 2.0; }},
      {"pointer.tick_mask_half_width_px", [](ReadoutConfig& c) { c.tuning.tick_mask_half_width_px = 10.0; }},
      {"pointer.tick_detect_dn", [](ReadoutConfig& c) { c.tuning.tick_detect_dn = 0.0; }},
      {"scale.tick_rows",
       [](ReadoutConfig& c) {
         c.shift.tick_rows = {-5, 10};
       }},
      {"scale.tick_rows",
       [](ReadoutConfig& c) {
         c.shift.tick_rows = {300, 200};  // inverted: not "the pointer rows"
       }},
      {"scale.shift_interval_frames", [](ReadoutConfig& c) { c.shift.interval_frames = 0; }},
      {"scale.shift_threshold_px", [](ReadoutConfig& c) { c.shift.threshold_px = 0.0; }},
  };
  for (const Case& k : cases) {
    ReadoutConfig c;
    k.spoil(c);
    const std::string message = error_of(c);
    EXPECT_NE(message.find(k.key), std::string::npos) << "expected '" << k.key << "' in: " << message;
  }
}

TEST(ReadoutConfig, ScaleConvertsBothWays) {
  ScaleConfig s{.zero_px = 300.0, .px_per_incr = 15.0, .sign = -1};
  EXPECT_DOUBLE_EQ(s.to_incr(270.0), 2.0);
  EXPECT_DOUBLE_EQ(s.to_px(s.to_incr(123.4)), 123.4);
}

TEST(ReadoutConfig, ParsesPolarityAndMaskingWords) {
  EXPECT_EQ(parse_polarity("dark"), Polarity::dark);
  EXPECT_EQ(parse_polarity("bright"), Polarity::bright);
  EXPECT_THROW((void)parse_polarity("Dark"), InputError);
  EXPECT_EQ(parse_tick_masking("auto"), TickMasking::automatic);
  EXPECT_EQ(parse_tick_masking("off"), TickMasking::off);
  EXPECT_THROW((void)parse_tick_masking("yes"), InputError);
  for (Polarity p : {Polarity::dark, Polarity::bright}) EXPECT_EQ(parse_polarity(name(p)), p);
  for (TickMasking m : {TickMasking::automatic, TickMasking::on, TickMasking::off}) {
    EXPECT_EQ(parse_tick_masking(name(m)), m);
  }
}

TEST(ReadoutStatus, NamesAreDistinctAndFlagsFormat) {
  const ReadoutStatus all[] = {
      ReadoutStatus::ok,         ReadoutStatus::empty_frame,     ReadoutStatus::wrong_type,
      ReadoutStatus::wrong_size, ReadoutStatus::too_dark,        ReadoutStatus::saturated,
      ReadoutStatus::no_pointer, ReadoutStatus::pointer_at_edge, ReadoutStatus::low_confidence};
  for (ReadoutStatus a : all) {
    EXPECT_FALSE(describe(a).empty());
    for (ReadoutStatus b : all) {
      if (a != b) {
        EXPECT_NE(name(a), name(b));
      }
    }
  }
  char text[64];
  EXPECT_EQ(format_confidence_flags(confidence::weak_match | confidence::poor_fit, text, sizeof text),
            std::string("weak_match,poor_fit").size());
  EXPECT_STREQ(text, "weak_match,poor_fit");
  char tiny[12];
  format_confidence_flags(confidence::weak_match | confidence::poor_fit, tiny, sizeof tiny);
  EXPECT_STREQ(tiny, "weak_match");  // what does not fit is left out, never cut in half
}

}  // namespace
}  // namespace gyrod::core::readout
