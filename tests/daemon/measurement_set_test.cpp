#include "daemon/measurement_set.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace gyrod::daemon {
namespace {

using ::testing::HasSubstr;

MeasurementContext site_context(double latitude = 50.92, int sign = -1) {
  MeasurementContext c;
  c.latitude_deg = latitude;
  c.reading_sigma_gon = 0.001;
  c.scale = ScaleSettings{320.0, 15.625, sign, false};
  c.source = "sim";
  return c;
}

SummaryRecord result(const char* id, MeasurementKind kind, double mean, double mean_sigma, double omega,
                     double omega_sigma) {
  SummaryRecord r;
  r.info.id = MeasurementId(id);
  r.info.kind = kind;
  r.info.context = site_context();
  r.fit.mean_incr = mean;
  r.fit.mean_sigma_incr = mean_sigma;
  r.fit.omega_rad_s = omega;
  r.fit.omega_sigma_rad_s = omega_sigma;
  r.fit.state = FitState::converged;
  return r;
}

// A field set-up in the paper's order: tape zero, gyro at two settings, tracking, azimuth.
std::vector<SummaryRecord> setup() {
  std::vector<SummaryRecord> rs;
  rs.push_back(result("t", MeasurementKind::tape_zero, 0.16707, 4.2e-4, 0.074801, 1e-6));
  auto g1 = result("g1", MeasurementKind::gyro, -0.44158, 1e-3, 0.01384750, 2e-7);
  g1.info.metadata.alpha_s_gon = Reading{307.2000, std::nullopt};
  g1.fit.omega2_rad_s = 9.63363;
  g1.fit.omega2_sigma_rad_s = 1e-6;
  rs.push_back(g1);
  auto g2 = result("g2", MeasurementKind::gyro, 0.58512, 1e-3, 0.01384760, 1e-7);
  g2.info.metadata.alpha_s_gon = Reading{307.0010, 0.0005};
  rs.push_back(g2);
  auto k = result("k", MeasurementKind::tracking, 0.0, 1e-3, 9.63713452, 1.3e-7);
  k.info.metadata.w1k_rad_s = Reading{0.01330603, 1.3e-7};
  rs.push_back(k);
  auto a = result("a", MeasurementKind::gyro, 0.08114, 1.4e-4, 0.0138, 1e-7);
  a.info.metadata.alpha_s_gon = Reading{307.1, std::nullopt};
  a.info.metadata.z_gon = Reading{12.3456, std::nullopt};
  rs.push_back(a);
  return rs;
}

SummaryRecord& by_id(std::vector<SummaryRecord>& rs, const char* id) {
  for (auto& r : rs) {
    if (r.info.id.view() == id) return r;
  }
  throw std::logic_error(id);
}

std::string error_of(const std::vector<SummaryRecord>& rs, const ExportSelection& selection) {
  try {
    (void)build_measurement_set(rs, selection, SiteInfo{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MeasurementSet, TheAzimuthIsNeverASetting) {
  const auto rs = setup();
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  // The azimuth result "a" is the latest gyro result, but it has z: the settings are the
  // two gyro results without z.
  EXPECT_EQ(set.sources.at("azimuth"), "a");
  EXPECT_EQ(set.sources.at("gyro2"), "g2");
  EXPECT_EQ(set.sources.at("gyro1"), "g1");
  EXPECT_EQ(set.sources.at("tape_zero"), "t");
  EXPECT_EQ(set.sources.at("tracking"), "k");
  const auto& p = set.quantities;
  EXPECT_EQ(p.at("u1").value, -0.44158);
  EXPECT_EQ(p.at("u2").value, 0.58512);
  EXPECT_EQ(p.at("alpha_s1").value, 307.2);
  EXPECT_EQ(p.at("alpha_s1").sigma, 0.001);   // the reading sigma stored with the result
  EXPECT_EQ(p.at("alpha_s2").sigma, 0.0005);  // the entered one
  // w1: inverse-variance weighted mean of both settings; the azimuth's own is not used.
  const double w_a = 1 / (2e-7 * 2e-7);
  const double w_b = 1 / (1e-7 * 1e-7);
  EXPECT_NEAR(p.at("w1").value, (w_a * 0.01384750 + w_b * 0.01384760) / (w_a + w_b), 1e-15);
  EXPECT_NEAR(p.at("w1").sigma, 1 / std::sqrt(w_a + w_b), 1e-15);
  EXPECT_EQ(p.at("w2").value, 9.63363);  // only g1 has the overtone
  EXPECT_EQ(p.at("w1k").value, 0.01330603);
  EXPECT_EQ(p.at("w2k").value, 9.63713452);
  EXPECT_EQ(p.at("w1t").value, 0.074801);  // tape zero's omega
  EXPECT_EQ(p.at("w1t").sigma, 1e-6);
  EXPECT_EQ(p.at("t_m").value, 0.16707);
  EXPECT_EQ(p.at("u").value, 0.08114);
  EXPECT_EQ(p.at("z").value, 12.3456);
  EXPECT_EQ(p.at("alpha_s").value, 307.1);
  // Latitude and scale from the results, not from the gyrod that answers.
  EXPECT_EQ(set.latitude_deg, 50.92);
  EXPECT_EQ(set.scale_sign, -1);
  EXPECT_TRUE(set.marked.empty());
  EXPECT_TRUE(set.skipped.empty());
  // No readings: the tracking north is missing, nothing else.
  EXPECT_THAT(set.missing, ::testing::UnorderedElementsAre("alpha_s_k", "u_k"));

  JsonWriter w;
  write_measurement_set(w, set);
  const auto j = nlohmann::json::parse(w.view());
  for (const char* name :
       {"w1", "w2", "w1k", "w2k", "w1t", "alpha_s1", "alpha_s2", "u1", "u2", "t_m", "u", "alpha_s", "z"}) {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_GT(j.at(name).at("sigma").get<double>(), 0.0) << name;
  }
  EXPECT_EQ(j.at("latitude_deg"), 50.92);
  EXPECT_EQ(j.at("scale_sign"), -1);
  EXPECT_EQ(j.at("meta").at("sources").at("azimuth"), "a");
  EXPECT_EQ(j.at("meta").at("results").size(), 5u);
  EXPECT_EQ(j.at("meta").at("scale").at("px_per_incr"), 15.625);
}

TEST(MeasurementSet, OnlyTheAzimuthSettingsComeFromGyroResultsWithoutZ) {
  auto rs = setup();
  // With only the azimuth chosen, the settings still come from the results without z.
  ExportSelection s;
  s.azimuth = "a";
  const MeasurementSet set = build_measurement_set(rs, s, SiteInfo{});
  EXPECT_EQ(set.sources.at("gyro2"), "g2");
  EXPECT_EQ(set.sources.at("gyro1"), "g1");
}

TEST(MeasurementSet, NoResultInTwoRoles) {
  const auto rs = setup();
  ExportSelection s;
  s.gyro2 = "a";
  EXPECT_THAT(error_of(rs, s), HasSubstr("result a has z, so it is the azimuth measurement"));
  s = {};
  s.gyro1 = "g1";
  s.gyro2 = "g1";
  EXPECT_THAT(error_of(rs, s), HasSubstr("cannot fill two roles"));
  s = {};
  s.azimuth = "g1";
  EXPECT_THAT(error_of(rs, s), HasSubstr("azimuth: result g1 has no z"));
  s = {};
  s.tape_zero = "g1";
  EXPECT_THAT(error_of(rs, s), HasSubstr("tape_zero: result g1 is a gyro measurement"));
  s = {};
  s.tape_zero = "nope";
  EXPECT_THAT(error_of(rs, s), HasSubstr("no result with id nope"));
  s = {};
  s.ids = {"t", "g1", "a"};
  s.azimuth = "a";  // listed and named: one role, fine
  EXPECT_EQ(error_of(rs, s), "no error");
}

TEST(MeasurementSet, SettingsAtTheSameAlphaSAreRefused) {
  auto rs = setup();
  by_id(rs, "g2").info.metadata.alpha_s_gon = Reading{307.2, std::nullopt};
  ExportSelection s;
  s.gyro1 = "g1";
  s.gyro2 = "g2";
  EXPECT_THAT(error_of(rs, s), HasSubstr("are at the same alpha_s"));
  // The automatic choice looks for another setting: with none, it takes no settings.
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_FALSE(set.sources.contains("gyro1"));
  EXPECT_FALSE(set.sources.contains("gyro2"));
}

TEST(MeasurementSet, ListedIdsTakeTheirRolesByKindAndZ) {
  auto rs = setup();
  auto g3 = result("g3", MeasurementKind::gyro, 0.1, 1e-3, 0.0138, 1e-7);
  g3.info.metadata.alpha_s_gon = Reading{307.1, std::nullopt};
  rs.push_back(g3);
  ExportSelection s;
  s.ids = {"g2", "a", "g1", "t"};
  const MeasurementSet set = build_measurement_set(rs, s, SiteInfo{});
  EXPECT_EQ(set.sources.at("gyro1"), "g1");  // oldest first
  EXPECT_EQ(set.sources.at("gyro2"), "g2");
  EXPECT_EQ(set.sources.at("azimuth"), "a");
  s.ids = {"g1", "g2", "g3"};
  EXPECT_THAT(error_of(rs, s), HasSubstr("more than two gyro results at settings"));
}

TEST(MeasurementSet, UnconvergedResultsAreRefusedUnlessNamed) {
  auto rs = setup();
  auto late = result("g2b", MeasurementKind::gyro, 0.6, 3e-3, 0.0138, 1e-6);
  late.info.metadata.alpha_s_gon = Reading{307.0010, std::nullopt};
  late.fit.state = FitState::estimating;
  rs.insert(rs.begin() + 3, late);
  // Automatic: passed over, with the reason.
  MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_EQ(set.sources.at("gyro2"), "g2");
  ASSERT_EQ(set.skipped.size(), 1u);
  EXPECT_THAT(set.skipped[0], HasSubstr("g2b (gyro2): not converged (state estimating)"));
  // Listed: refused, naming the way to use it anyway.
  ExportSelection s;
  s.ids = {"g1", "g2b"};
  const std::string e = error_of(rs, s);
  EXPECT_THAT(e, HasSubstr("result g2b is refused: not converged (state estimating)"));
  EXPECT_THAT(e, HasSubstr("gyroctl export --gyro2 g2b"));
  // Named: used and marked.
  s = {};
  s.gyro2 = "g2b";
  set = build_measurement_set(rs, s, SiteInfo{});
  EXPECT_EQ(set.sources.at("gyro2"), "g2b");
  EXPECT_THAT(set.marked.at("gyro2"), HasSubstr("not converged"));
  JsonWriter w;
  write_measurement_set(w, set);
  EXPECT_THAT(nlohmann::json::parse(w.view()).at("meta").at("marked").at("gyro2").get<std::string>(),
              HasSubstr("not converged"));
}

TEST(MeasurementSet, RecoveredAndFitlessResultsAreRefused) {
  auto rs = setup();
  by_id(rs, "t").end = EndReason::recovered;
  auto& k = by_id(rs, "k");
  k.fit.omega_rad_s.reset();
  k.fit.omega_sigma_rad_s.reset();
  k.info.metadata.w1k_rad_s.reset();
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_FALSE(set.sources.contains("tape_zero"));
  EXPECT_FALSE(set.sources.contains("tracking"));
  ASSERT_EQ(set.skipped.size(), 2u);
  EXPECT_THAT(set.skipped[0] + set.skipped[1], HasSubstr("recovered after a crash"));
  EXPECT_THAT(set.skipped[0] + set.skipped[1], HasSubstr("no fit of the fast oscillation (w2k)"));
  EXPECT_THAT(set.skipped[0] + set.skipped[1], HasSubstr("no w1k"));
  EXPECT_THAT(set.missing, ::testing::IsSupersetOf({"t_m", "w1t", "w1k", "w2k"}));
  EXPECT_EQ(refusal(by_id(rs, "a"), "azimuth"), "");
  EXPECT_THAT(refusal(by_id(rs, "a"), "nonsense"), HasSubstr("no role"));
}

TEST(MeasurementSet, W1kAndTheTrackingNorthFromTheReadings) {
  auto rs = setup();
  auto& k = by_id(rs, "k");
  k.info.metadata.w1k_rad_s.reset();
  ReadingsFitFields fit;
  fit.readings = 16;
  fit.used = 16;
  fit.w1k_rad_s = 0.0133061;
  fit.w1k_sigma_rad_s = 1.1e-5;
  fit.mean_gon = 307.0987;
  fit.mean_sigma_gon = 0.0023;
  k.info.readings_fit = fit;
  k.fit.mean_incr = 0.031;
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_EQ(set.quantities.at("w1k").value, 0.0133061);
  EXPECT_EQ(set.quantities.at("w1k").sigma, 1.1e-5);
  EXPECT_EQ(set.quantities.at("alpha_s_k").value, 307.0987);
  EXPECT_EQ(set.quantities.at("u_k").value, 0.031);
  EXPECT_TRUE(set.missing.empty());
  // Readings that do not determine w1k: refused with their reason.
  fit.w1k_rad_s.reset();
  fit.w1k_sigma_rad_s.reset();
  fit.mean_gon.reset();
  fit.reason = "8 readings, need at least 12";
  k.info.readings_fit = fit;
  EXPECT_THAT(refusal(k, "tracking"), HasSubstr("w1k not determined from the 16 circle readings: 8 readings"));
}

TEST(MeasurementSet, MixedLatitudesAndScalesAreRefused) {
  auto rs = setup();
  by_id(rs, "g2").info.context.latitude_deg = 51.0;
  EXPECT_THAT(error_of(rs, {}), HasSubstr("measured at different latitudes: t at 50.92 deg, g2 at 51 deg"));
  rs = setup();
  by_id(rs, "g2").info.context.scale->zero_px = 321.5;
  EXPECT_THAT(error_of(rs, {}), HasSubstr("different [scale] settings"));
  ExportSelection allow;
  allow.allow_mixed_scale = true;
  const MeasurementSet set = build_measurement_set(rs, allow, SiteInfo{});
  EXPECT_FALSE(set.scale);
  EXPECT_THAT(set.notes, ::testing::Contains(HasSubstr("different [scale] settings (allowed)")));
  by_id(rs, "g2").info.context.scale->sign = 1;
  try {
    (void)build_measurement_set(rs, allow, SiteInfo{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("opposite scale signs"));
  }
}

TEST(MeasurementSet, ResultsFromBeforeTheContextUseTheConfig) {
  auto rs = setup();
  for (auto& r : rs) r.info.context = MeasurementContext{};
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{47.5, 1, 0.002});
  EXPECT_EQ(set.latitude_deg, 47.5);
  EXPECT_EQ(set.scale_sign, 1);
  EXPECT_EQ(set.quantities.at("alpha_s1").sigma, 0.002);
  EXPECT_THAT(set.notes, ::testing::Contains(HasSubstr("from gyrod's config for t, g1, g2, k, a")));
}

TEST(MeasurementSet, ListsWhatIsMissing) {
  std::vector<SummaryRecord> rs;
  rs.push_back(result("t", MeasurementKind::tape_zero, 0.16707, 4.2e-4, 0.074801, 1e-6));
  rs.back().info.context.latitude_deg.reset();
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_EQ(set.quantities.size(), 2u);  // t_m, w1t
  EXPECT_THAT(set.missing, ::testing::UnorderedElementsAre("w1", "w2", "w1k", "w2k", "alpha_s1", "alpha_s2", "u1", "u2",
                                                           "u", "alpha_s", "z", "latitude_deg"));
  JsonWriter w;
  write_measurement_set(w, set);
  EXPECT_FALSE(nlohmann::json::parse(w.view()).contains("latitude_deg"));
}

}  // namespace
}  // namespace gyrod::daemon
