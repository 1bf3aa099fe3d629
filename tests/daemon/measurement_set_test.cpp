#include "daemon/measurement_set.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace gyrod::daemon {
namespace {

SummaryRecord result(const char* id, MeasurementKind kind, double mean, double mean_sigma, double omega,
                     double omega_sigma) {
  SummaryRecord r;
  r.info.id = MeasurementId(id);
  r.info.kind = kind;
  r.fit.mean_incr = mean;
  r.fit.mean_sigma_incr = mean_sigma;
  r.fit.omega_rad_s = omega;
  r.fit.omega_sigma_rad_s = omega_sigma;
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

TEST(MeasurementSet, MapsEveryRoleToTheIssue5Names) {
  const auto rs = setup();
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{50.92, -1, 0.001});
  const auto& q = set.quantities;
  // The azimuth measurement is also the latest gyro at a setting: gyro2 is "a", gyro1 the
  // latest before it at another setting ("g2"). Choose explicitly for the paper's pair.
  EXPECT_EQ(set.sources.at("gyro2"), "a");
  EXPECT_EQ(set.sources.at("gyro1"), "g2");
  const MeasurementSet paper = build_measurement_set(
      rs, ExportSelection{std::nullopt, "g1", "g2", std::nullopt, std::nullopt}, SiteInfo{50.92, -1, 0.001});
  const auto& p = paper.quantities;
  EXPECT_EQ(p.at("u1").value, -0.44158);
  EXPECT_EQ(p.at("u2").value, 0.58512);
  EXPECT_EQ(p.at("alpha_s1").value, 307.2);
  EXPECT_EQ(p.at("alpha_s1").sigma, 0.001);   // the site's reading sigma
  EXPECT_EQ(p.at("alpha_s2").sigma, 0.0005);  // the entered one
  // w1: inverse-variance weighted mean of both gyro measurements.
  const double w_a = 1 / (2e-7 * 2e-7);
  const double w_b = 1 / (1e-7 * 1e-7);
  EXPECT_NEAR(p.at("w1").value, (w_a * 0.01384750 + w_b * 0.01384760) / (w_a + w_b), 1e-15);
  EXPECT_NEAR(p.at("w1").sigma, 1 / std::sqrt(w_a + w_b), 1e-15);
  EXPECT_EQ(p.at("w2").value, 9.63363);  // only g1 has the overtone
  EXPECT_EQ(p.at("w1k").value, 0.01330603);
  EXPECT_EQ(p.at("w2k").value, 9.63713452);
  EXPECT_EQ(p.at("t_m").value, 0.16707);
  EXPECT_EQ(p.at("t_m").sigma, 4.2e-4);
  EXPECT_EQ(p.at("u").value, 0.08114);
  EXPECT_EQ(p.at("z").value, 12.3456);
  EXPECT_EQ(p.at("alpha_s").value, 307.1);
  EXPECT_TRUE(paper.missing.empty());
  EXPECT_EQ(q.size() + 1, p.size());
  EXPECT_EQ(set.missing, std::vector<std::string>{"w2"});  // neither "a" nor "g2" has the overtone

  JsonWriter w;
  write_measurement_set(w, paper);
  const auto j = nlohmann::json::parse(w.view());
  for (const char* name : {"w1", "w2", "w1k", "w2k", "alpha_s1", "alpha_s2", "u1", "u2", "t_m", "u", "alpha_s", "z"}) {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_TRUE(j.at(name).at("value").is_number()) << name;
    EXPECT_GT(j.at(name).at("sigma").get<double>(), 0.0) << name;
  }
  EXPECT_EQ(j.at("latitude_deg"), 50.92);
  EXPECT_EQ(j.at("scale_sign"), -1);
}

TEST(MeasurementSet, ListsWhatIsMissing) {
  std::vector<SummaryRecord> rs;
  rs.push_back(result("t", MeasurementKind::tape_zero, 0.16707, 4.2e-4, 0.074801, 1e-6));
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_EQ(set.quantities.size(), 1u);
  EXPECT_THAT(set.missing, ::testing::UnorderedElementsAre("w1", "w2", "w1k", "w2k", "alpha_s1", "alpha_s2", "u1", "u2",
                                                           "u", "alpha_s", "z", "latitude_deg"));
  JsonWriter w;
  write_measurement_set(w, set);
  EXPECT_FALSE(nlohmann::json::parse(w.view()).contains("latitude_deg"));
}

TEST(MeasurementSet, ResultsWithoutAMeanAreSkipped) {
  auto rs = setup();
  rs.push_back(result("t2", MeasurementKind::tape_zero, 0.0, 0.0, 0.0, 0.0));
  rs.back().fit.mean_incr.reset();
  const MeasurementSet set = build_measurement_set(rs, {}, SiteInfo{});
  EXPECT_EQ(set.sources.at("tape_zero"), "t");
}

TEST(MeasurementSet, BadSelectionsAreErrors) {
  const auto rs = setup();
  EXPECT_THROW((void)build_measurement_set(rs, ExportSelection{"nope", {}, {}, {}, {}}, SiteInfo{}), InputError);
  try {
    (void)build_measurement_set(rs, ExportSelection{"g1", {}, {}, {}, {}}, SiteInfo{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("tape_zero: result g1 is a gyro measurement"));
  }
}

}  // namespace
}  // namespace gyrod::daemon
