#include "engine/tamp/tamp_config.h"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::tamp {
namespace {

// tamp.json with one field changed (or removed: null), written to a file of its own
std::filesystem::path TampJsonWith(const std::string& key, const nlohmann::json& value) {
  std::ifstream in(AssetPath("config/tamp.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  if (value.is_null()) {
    j.erase(key);
  } else {
    j[key] = value;
  }
  const std::filesystem::path p = pushtamp::testing_support::TestTempDir() / ("tamp-" + key + ".json");
  std::ofstream(p) << j.dump(2);
  return p;
}

// the loader's error for that file, "" when it loads
std::string TampConfigError(const std::filesystem::path& p) {
  try {
    LoadTampConfig(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TampConfig, TheGraspModelsSettingsLoadFromBothConfigs) {
  for (const TampConfig& c : {DefaultTampConfig(), ReferenceTampConfig()}) {
    EXPECT_DOUBLE_EQ(c.grasp_sweep_clearance_m, 0.001);
    EXPECT_DOUBLE_EQ(c.min_pad_overlap_m, 0.015);
  }
}

TEST(TampConfig, ANegativeOrMissingSweepClearanceOrPadOverlapIsRefusedNamingTheField) {
  const std::string negative = TampConfigError(TampJsonWith("min_pad_overlap_m", -0.001));
  EXPECT_NE(negative.find("'min_pad_overlap_m'"), std::string::npos) << negative;
  EXPECT_NE(negative.find(">= 0"), std::string::npos) << negative;
  for (const std::string key : {"grasp_sweep_clearance_m", "min_pad_overlap_m"}) {
    const std::string missing = TampConfigError(TampJsonWith(key, nullptr));
    EXPECT_NE(missing.find(key), std::string::npos) << missing;
    EXPECT_NE(TampConfigError(TampJsonWith(key, "1 mm")).find(key), std::string::npos);
    // zero is a setting (no clearance, any overlap)
    EXPECT_EQ(TampConfigError(TampJsonWith(key, 0.0)), "");
  }
}

// a clearance below zero is a penetration allowance (the authors' 1 cm, tamp-authors.json), at
// most 2 cm
TEST(TampConfig, AClearanceMayAllowUpToTwoCentimetresOfPenetration) {
  for (const std::string key : {"grasp_sweep_clearance_m", "finger_clearance_m", "trajectory_margin_m"}) {
    EXPECT_EQ(TampConfigError(TampJsonWith(key, -0.01)), "") << key;
    const std::string deep = TampConfigError(TampJsonWith(key, -0.03));
    EXPECT_NE(deep.find(key), std::string::npos) << deep;
    EXPECT_NE(deep.find(">= -0.02"), std::string::npos) << deep;
  }
  const TampConfig authors = LoadTampConfig(AssetPath("config/tamp-authors.json"));
  EXPECT_DOUBLE_EQ(authors.finger_clearance_m, -0.01);
  EXPECT_EQ(authors.grasp_offsets_m, std::vector<double>{0.0});
  EXPECT_EQ(authors.grasp_yaw_offsets_rad, std::vector<double>{0.0});
  EXPECT_DOUBLE_EQ(authors.time_limit_s, 20.0);
  EXPECT_EQ(authors.algorithm, "adaptive");
}

// the lift rule's two settings: optional (older files load with the defaults), a peel that could
// not open the gap the lift needs is refused naming the field, 0 turns the rule off
TEST(TampConfig, TheLiftRulesSettingsAreOptionalAndAPeelShorterThanTheGapIsRefused) {
  EXPECT_DOUBLE_EQ(DefaultTampConfig().lift_press_gap_m, 0.0005);
  EXPECT_DOUBLE_EQ(DefaultTampConfig().peel_distance_m, 0.002);
  for (const std::string key : {"lift_press_gap_m", "peel_distance_m"}) EXPECT_EQ(TampConfigError(TampJsonWith(key, nullptr)), "") << key;
  const std::string short_peel = TampConfigError(TampJsonWith("peel_distance_m", 0.0004));
  EXPECT_NE(short_peel.find("'peel_distance_m'"), std::string::npos) << short_peel;
  EXPECT_NE(short_peel.find("lift_press_gap_m"), std::string::npos) << short_peel;
  EXPECT_NE(TampConfigError(TampJsonWith("lift_press_gap_m", -0.001)).find("lift_press_gap_m"), std::string::npos);
  EXPECT_DOUBLE_EQ(LoadTampConfig(AssetPath("config/tamp-authors.json")).lift_press_gap_m, 0.0);
}

TEST(TampConfig, TheSupportTestsSettingsAreOptionalAndTheAuthorsSolverHasNone) {
  EXPECT_TRUE(DefaultTampConfig().support_test);
  EXPECT_DOUBLE_EQ(DefaultTampConfig().support_margin_m, 0.002);
  for (const std::string key : {"support_test", "support_margin_m"}) EXPECT_EQ(TampConfigError(TampJsonWith(key, nullptr)), "") << key;
  EXPECT_NE(TampConfigError(TampJsonWith("support_margin_m", -0.001)).find("support_margin_m"), std::string::npos);
  EXPECT_NE(TampConfigError(TampJsonWith("support_test", 1)).find("support_test"), std::string::npos);
  EXPECT_FALSE(LoadTampConfig(AssetPath("config/tamp-authors.json")).support_test);
}

}  // namespace
}  // namespace pushtamp::tamp
