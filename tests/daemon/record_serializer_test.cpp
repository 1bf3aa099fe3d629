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
  f.mean_sigma_stat_incr = 0.00012;
  f.mean_sigma_sys_incr = 0.0000721;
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
  f.residual_chi2 = 1.02;
  f.sigma_inflation = 1.25;
  f.rejected_recent = 0.004;
  f.state = FitState::estimating;
  f.state_reason.assign("estimating: sigma_b 1.40e-04 incr > target 1.00e-04 incr");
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
  // The two parts of mean_sigma (the total), the checks and the state's reason.
  EXPECT_EQ(j.at("mean_sigma_stat"), 0.00012);
  EXPECT_EQ(j.at("mean_sigma_sys"), 0.0000721);
  EXPECT_EQ(j.at("residual_chi2"), 1.02);
  EXPECT_EQ(j.at("sigma_inflation"), 1.25);
  EXPECT_EQ(j.at("rejected_recent"), 0.004);
  EXPECT_EQ(j.at("state_reason"), "estimating: sigma_b 1.40e-04 incr > target 1.00e-04 incr");
  EXPECT_FALSE(j.contains("likely_kind"));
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
  s.fit.state = FitState::suspect;
  s.fit.state_reason.assign("suspect: the robust loss rejects the frames since t = 450.0 s");
  s.fit.likely_kind = MeasurementKind::gyro;
  JsonWriter w;
  write_summary(w, s, "t1");
  const json j = line_to_json(w);
  EXPECT_EQ(j.at("class"), "SUMMARY");
  EXPECT_EQ(j.at("state"), "suspect");
  EXPECT_EQ(j.at("state_reason"), "suspect: the robust loss rejects the frames since t = 450.0 s");
  EXPECT_EQ(j.at("mean_sigma"), 0.00014);
  EXPECT_EQ(j.at("mean_sigma_stat"), 0.00012);
  EXPECT_EQ(j.at("mean_sigma_sys"), 0.0000721);
  EXPECT_EQ(j.at("likely_kind"), "gyro");
  EXPECT_EQ(j.at("tag"), "t1");
  EXPECT_EQ(j.at("frames"), 22500);
  EXPECT_EQ(j.at("frames_lost"), 3);
  EXPECT_EQ(j.at("kind"), "tape-zero");
  EXPECT_EQ(j.at("end"), "end-of-stream");
  EXPECT_FALSE(j.contains("z_sigma"));
  EXPECT_EQ(summary_from_json(j), s);
}

TEST(FitEventRecord, IsAnEventLineWithItsMessage) {
  FitEventRecord e;
  e.measurement = MeasurementId("20250301-101502-gyro");
  e.seq = 11301;
  e.t_s = 452.04;
  e.event = "rejected_run";
  e.since_s = 450.0;
  e.frames = 51;
  e.message.assign("the robust loss rejects the frames since t = 450.0 s (51 frames)");
  JsonWriter w;
  write_fit_event(w, e);
  EXPECT_EQ(line_to_json(w), json::parse(R"json({"class":"EVENT","event":"rejected_run",
      "measurement":"20250301-101502-gyro","seq":11301,"t":452.04,"since":450.0,"frames":51,
      "message":"the robust loss rejects the frames since t = 450.0 s (51 frames)"})json"));
  e.event = "suspect";
  e.frames.reset();
  w.clear();
  write_fit_event(w, e);
  EXPECT_FALSE(line_to_json(w).contains("frames"));
}

TEST(FixedText, TruncatesAndCompares) {
  FixedText a;
  EXPECT_TRUE(a.empty());
  a.assign(std::string(500, 'x'));
  EXPECT_EQ(a.view().size(), a.chars.size() - 1);
  FixedText b;
  b.assign(std::string(300, 'x'));
  EXPECT_EQ(a, b);
  b.assign("y");
  EXPECT_FALSE(a == b);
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
  latest.fit.state_reason.assign("acquiring: period 84 s: this looks like a tape-zero swing, not gyro (~453 s)");
  latest.fit.likely_kind = MeasurementKind::tape_zero;
  s.latest = latest;
  write_status(w, s);
  j = line_to_json(w);
  EXPECT_EQ(j.at("class"), "STATUS");
  EXPECT_EQ(j.at("measurement"), "m1");
  EXPECT_EQ(j.at("state"), "acquiring");
  EXPECT_EQ(j.at("state_reason"), "acquiring: period 84 s: this looks like a tape-zero swing, not gyro (~453 s)");
  EXPECT_EQ(j.at("likely_kind"), "tape-zero");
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
  EXPECT_THROW((void)fit_fields_from_json(json::parse(R"({"mean_sigma_sys":[1]})")), InputError);
  // An unknown kind in the advisory likely_kind (a newer gyrod wrote it) is left out.
  EXPECT_FALSE(fit_fields_from_json(json::parse(R"({"likely_kind":"pendulum"})")).likely_kind);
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
