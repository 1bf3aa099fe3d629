#include "daemon/record_serializer.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "daemon/protocol.hpp"
#include "daemon/record_reader.hpp"

namespace gyrod::daemon {
namespace {

using nlohmann::json;

FitFields full_fit() {
  FitFields f;
  f.mean_incr = 0.08114;
  f.mean_sigma_incr = 0.00014;
  f.omega_rad_s = 0.01387086;
  f.omega_sigma_rad_s = 8e-8;
  f.amplitude_incr = 6.2173;
  f.amplitude_sigma_incr = 4e-4;
  f.damping_per_s = -4.46e-6;
  f.damping_sigma_per_s = 8e-8;
  f.drift_incr_per_s = 1e-4;
  f.omega2_rad_s = 9.6336;
  f.omega2_sigma_rad_s = 1e-5;
  f.residual_rms_incr = 0.02;
  f.time_to_target_s = 12.5;
  f.state = FitState::estimating;
  return f;
}

json line_to_json(const JsonWriter& w) {
  EXPECT_FALSE(w.view().empty());
  EXPECT_EQ(w.view().back(), '\n');
  EXPECT_EQ(std::count(w.view().begin(), w.view().end(), '\n'), 1);
  return json::parse(w.view());
}

TEST(FrameRecord, HasTheContractFieldsWithTheirUnits) {
  FrameRecord f;
  f.seq = 42;
  f.t_s = 1.68;
  f.position_incr = -3.25;
  f.position_px = 269.21875;
  f.measurement = MeasurementId("20250301-101502-gyro");
  f.frames_lost = 2;
  f.fit = full_fit();
  JsonWriter w;
  write_frame(w, f);
  const json j = line_to_json(w);
  EXPECT_EQ(j.at("class"), "FRAME");
  EXPECT_EQ(j.at("seq"), 42);
  EXPECT_EQ(j.at("t"), 1.68);
  EXPECT_EQ(j.at("position"), -3.25);
  EXPECT_EQ(j.at("position_px"), 269.21875);
  EXPECT_EQ(j.at("mean"), 0.08114);
  EXPECT_EQ(j.at("mean_sigma"), 0.00014);
  EXPECT_EQ(j.at("omega"), 0.01387086);
  EXPECT_EQ(j.at("omega_sigma"), 8e-8);
  EXPECT_EQ(j.at("amplitude"), 6.2173);
  EXPECT_EQ(j.at("damping"), -4.46e-6);
  EXPECT_EQ(j.at("state"), "estimating");
  EXPECT_EQ(j.at("measurement"), "20250301-101502-gyro");
  EXPECT_EQ(j.at("frames_lost"), 2);
  EXPECT_EQ(fit_fields_from_json(j), f.fit);
}

TEST(FrameRecord, OmitsEveryFieldWithoutAValue) {
  FrameRecord f;
  f.seq = 7;
  f.reason = "no pointer: contrast below pointer.min_contrast_dn";
  JsonWriter w;
  write_frame(w, f);
  const json j = line_to_json(w);
  EXPECT_EQ(j, json::parse(R"({"class":"FRAME","seq":7,"reason":"no pointer: contrast below pointer.min_contrast_dn",
                                "state":"idle"})"));
  for (const auto& [key, value] : j.items()) EXPECT_FALSE(value.is_null()) << key;
}

TEST(SummaryRecord, RoundTripsThroughJson) {
  SummaryRecord s;
  s.info.id = MeasurementId("20250301-101502-tape-zero");
  s.info.kind = MeasurementKind::tape_zero;
  s.info.started_utc = "2025-03-01T10:15:02Z";
  s.info.metadata.alpha_s_gon = Reading{307.2, 0.001};
  s.info.metadata.z_gon = Reading{12.5, std::nullopt};
  s.info.metadata.w1k_rad_s = Reading{0.01330603, 1.3e-7};
  s.info.metadata.notes = {{"2025-03-01T10:15:02Z", "line 3, \"north\" shaft"}, {"2025-03-01T10:30:02Z", "stopped"}};
  s.ended_utc = "2025-03-01T10:30:02Z";
  s.t_s = 900.0;
  s.frames = 22500;
  s.frames_lost = 3;
  s.end = EndReason::end_of_stream;
  s.fit = full_fit();
  s.fit.state = FitState::converged;
  JsonWriter w;
  write_summary(w, s, "t1");
  const json j = line_to_json(w);
  EXPECT_EQ(j.at("class"), "SUMMARY");
  EXPECT_EQ(j.at("tag"), "t1");
  EXPECT_EQ(j.at("frames"), 22500);
  EXPECT_EQ(j.at("frames_lost"), 3);
  EXPECT_EQ(j.at("kind"), "tape-zero");
  EXPECT_EQ(j.at("end"), "end-of-stream");
  EXPECT_FALSE(j.contains("z_sigma"));
  EXPECT_EQ(summary_from_json(j), s);
}

TEST(Records, VersionStatusErrorWatchDropped) {
  JsonWriter w;
  write_version(w);
  json j = line_to_json(w);
  EXPECT_EQ(j.at("class"), "VERSION");
  EXPECT_EQ(j.at("proto_major"), kProtoMajor);
  EXPECT_EQ(j.at("proto_minor"), kProtoMinor);
  EXPECT_EQ(j.at("release"), std::string(kRelease));

  w.clear();
  write_error(w, "bad \"thing\"", "x");
  j = line_to_json(w);
  EXPECT_EQ(j, json::parse(R"({"class":"ERROR","message":"bad \"thing\"","tag":"x"})"));

  w.clear();
  StatusRecord s;
  s.source = "sim";
  s.source_state = "streaming";
  s.fps = 25.0;
  s.measurement = MeasurementInfo{MeasurementId("m1"), MeasurementKind::gyro, "2025-03-01T10:15:02Z", {}, {}, {}};
  FrameRecord latest;
  latest.seq = 9;
  latest.t_s = 0.36;
  latest.fit.state = FitState::acquiring;
  s.latest = latest;
  write_status(w, s);
  j = line_to_json(w);
  EXPECT_EQ(j.at("class"), "STATUS");
  EXPECT_EQ(j.at("measurement"), "m1");
  EXPECT_EQ(j.at("state"), "acquiring");
  EXPECT_EQ(j.at("seq"), 9);
  EXPECT_EQ(j.at("journal"), "ok");

  w.clear();
  write_watch(w, true, 5);
  EXPECT_EQ(line_to_json(w), json::parse(R"({"class":"WATCH","enable":true,"decimate":5})"));
  w.clear();
  write_dropped(w, 17);
  EXPECT_EQ(line_to_json(w), json::parse(R"({"class":"DROPPED","records":17})"));
}

TEST(RecordReader, WrongTypesNameTheField) {
  EXPECT_THROW((void)fit_fields_from_json(json::parse(R"({"mean":"x"})")), InputError);
  EXPECT_THROW((void)fit_fields_from_json(json::parse(R"({"state":"sleeping"})")), InputError);
  try {
    (void)summary_from_json(json::parse(R"({"id":"a","kind":"gyro","frames":1.5})"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames"), std::string::npos);
  }
}

TEST(MeasurementId, TruncatesToCapacity) {
  const std::string long_id(100, 'a');
  EXPECT_EQ(MeasurementId(long_id).view().size(), MeasurementId::kCapacity);
  EXPECT_TRUE(MeasurementId().empty());
}

}  // namespace
}  // namespace gyrod::daemon
