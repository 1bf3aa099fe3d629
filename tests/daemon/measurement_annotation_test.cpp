// Notes are appended with their time, never replaced; circle readings refit w1k.
#include "daemon/measurement_annotation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/fit/synthetic_readings.hpp"
#include "daemon/json_writer.hpp"
#include "daemon/record_reader.hpp"
#include "daemon/record_serializer.hpp"

namespace gyrod::daemon {
namespace {

using ::testing::HasSubstr;

MeasurementInfo tracking() {
  MeasurementInfo info;
  info.id = MeasurementId("20250301-104510-tracking");
  info.kind = MeasurementKind::tracking;
  info.started_utc = "2025-03-01T10:45:10Z";
  info.metadata.notes = {{"2025-03-01T10:45:10Z", "start note"}};
  return info;
}

TEST(Annotation, AStopNoteDoesNotReplaceTheStartNote) {
  MeasurementInfo info = tracking();
  MeasurementMetadata stop;
  stop.notes = {{"2025-03-01T10:55:00Z", "stop note"}};
  stop.alpha_s_gon = Reading{307.1, std::nullopt};
  annotate(info, stop);
  ASSERT_EQ(info.metadata.notes.size(), 2u);
  EXPECT_EQ(info.metadata.notes[0].text, "start note");
  EXPECT_EQ(info.metadata.notes[1], (Note{"2025-03-01T10:55:00Z", "stop note"}));
  EXPECT_EQ(info.metadata.note_text(), "start note; stop note");
  // A correction of a reading replaces it.
  MeasurementMetadata fix;
  fix.alpha_s_gon = Reading{307.2, 0.0005};
  annotate(info, fix);
  EXPECT_EQ(info.metadata.alpha_s_gon, (Reading{307.2, 0.0005}));
  EXPECT_EQ(info.metadata.notes.size(), 2u);
  // On the wire: both notes with their times, and "note" their texts.
  JsonWriter w;
  w.begin_object();
  write_info_members(w, info, false);
  w.end_object();
  const auto j = nlohmann::json::parse(w.view());
  EXPECT_EQ(j.at("note"), "start note; stop note");
  EXPECT_EQ(j.at("notes").size(), 2u);
  EXPECT_EQ(j.at("notes")[1].at("utc"), "2025-03-01T10:55:00Z");
  EXPECT_EQ(metadata_from_json(j).notes, info.metadata.notes);
}

TEST(Annotation, ReadingsRefitW1k) {
  MeasurementInfo info = tracking();
  core::fit::ReadingsSpec spec;
  spec.count = 16;
  spec.seed = 4;
  const auto all = core::fit::make_readings(spec);
  MeasurementMetadata first;
  first.readings.assign(all.begin(), all.begin() + 6);
  annotate(info, first);
  ASSERT_TRUE(info.readings_fit);
  EXPECT_EQ(info.readings_fit->readings, 6);
  EXPECT_FALSE(info.readings_fit->w1k_rad_s);
  EXPECT_THAT(info.readings_fit->reason, HasSubstr("6 readings, need at least 12"));
  MeasurementMetadata rest;
  rest.readings.assign(all.begin() + 6, all.end());
  EXPECT_EQ(annotation_problem(info, rest), "");
  annotate(info, rest);
  ASSERT_TRUE(info.readings_fit->w1k_rad_s) << info.readings_fit->reason;
  EXPECT_NEAR(*info.readings_fit->w1k_rad_s, spec.omega_rad_s, 4 * *info.readings_fit->w1k_sigma_rad_s);
  EXPECT_NEAR(*info.readings_fit->mean_gon, spec.mean_gon, 4 * *info.readings_fit->mean_sigma_gon);
  EXPECT_EQ(info.metadata.readings.size(), 16u);
  // The fit's w1k is published as w1k, marked as coming from the readings; read back, it
  // is not taken for an entered one.
  JsonWriter w;
  w.begin_object();
  write_info_members(w, info, true);
  w.end_object();
  const auto j = nlohmann::json::parse(w.view());
  EXPECT_EQ(j.at("w1k_source"), "readings");
  EXPECT_EQ(j.at("readings"), 16);
  EXPECT_EQ(j.at("circle_readings").size(), 16u);
  const MeasurementMetadata back = metadata_from_json(j);
  EXPECT_FALSE(back.w1k_rad_s);
  EXPECT_EQ(back.readings, info.metadata.readings);
}

TEST(Annotation, Problems) {
  MeasurementInfo info = tracking();
  MeasurementMetadata one;
  one.readings = {{10.0, 307.1}};
  annotate(info, one);
  EXPECT_THAT(annotation_problem(info, one), HasSubstr("already has a circle reading at t = 10"));
  MeasurementInfo gyro = tracking();
  gyro.kind = MeasurementKind::gyro;
  EXPECT_THAT(annotation_problem(gyro, one), HasSubstr("circle readings belong to a tracking measurement"));
  MeasurementMetadata many;
  many.notes.assign(kMaxNotes, Note{"", "x"});
  EXPECT_THAT(annotation_problem(info, many), HasSubstr("the most a result keeps is"));
}

}  // namespace
}  // namespace gyrod::daemon
