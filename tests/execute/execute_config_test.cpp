#include "engine/execute/execute_config.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/execute/failure.h"
#include "tests/support/test_support.h"

namespace pushtamp::execute {
namespace {

namespace fs = std::filesystem;

// the shipped settings: the panda's published limits, the hand, physical plans and kinematic pushes
TEST(ExecuteConfig, TheShippedSettingsAreThePandasPublishedOnes) {
  const ExecuteConfig& c = DefaultExecuteConfig();
  EXPECT_EQ(c.mode, ExecutionMode::kPhysical);
  EXPECT_EQ(c.push_mode, ExecutionMode::kKinematic);
  EXPECT_DOUBLE_EQ(c.max_torque_nm[0], 87.0);
  EXPECT_DOUBLE_EQ(c.max_torque_nm[6], 12.0);
  EXPECT_DOUBLE_EQ(c.max_acceleration_radps2[1], 7.5);
  EXPECT_DOUBLE_EQ(c.max_velocity_radps[4], 2.61);
  EXPECT_DOUBLE_EQ(c.grasp_force_n, 70.0);
  EXPECT_DOUBLE_EQ(c.collision_force_threshold_n, 20.0);
}

// a bad field is refused naming the file and the field
TEST(ExecuteConfig, ABadFieldIsRefusedNamingTheFileAndField) {
  const fs::path dir = testing_support::TestTempDir() / "execute_config";
  fs::create_directories(dir);
  nlohmann::json good = ParseJsonFile(AssetPath("config/execute.json").string());
  struct Case {
    std::string key;
    nlohmann::json value;
  };
  for (const Case& c : {Case{"mode", "teleport"}, Case{"tracking_tolerance_rad", -1.0}, Case{"velocity_scale", 1.5},
                        Case{"slip_tolerance_m", "far"}, Case{"approach_velocity_scale", 0.0},
                        Case{"corner_blend_s", -0.05}, Case{"solver_iterations", 0}, Case{"solver_iterations", 2.5},
                        Case{"scene_starts_at_rest", "yes"}}) {
    nlohmann::json j = good;
    j[c.key] = c.value;
    const fs::path file = dir / ("execute_" + c.key + ".json");
    std::ofstream(file) << j.dump();
    try {
      LoadExecuteConfig(AssetPath("config/robot.json"), file);
      ADD_FAILURE() << c.key << " was accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      EXPECT_NE(what.find(c.key), std::string::npos) << what;
    }
  }
  nlohmann::json robot = ParseJsonFile(AssetPath("config/robot.json").string());
  // scene_starts_at_rest is optional (older files load, at rest) and read when there
  nlohmann::json without = good;
  without.erase("scene_starts_at_rest");
  without.erase("scene_starts_at_rest_comment");
  const fs::path older = dir / "execute_older.json";
  std::ofstream(older) << without.dump();
  EXPECT_TRUE(LoadExecuteConfig(AssetPath("config/robot.json"), older).scene_starts_at_rest);
  without["scene_starts_at_rest"] = false;
  const fs::path awake = dir / "execute_awake.json";
  std::ofstream(awake) << without.dump();
  EXPECT_FALSE(LoadExecuteConfig(AssetPath("config/robot.json"), awake).scene_starts_at_rest);
  robot["limits"]["max_torque_nm"] = {87, 87, 87};
  const fs::path bad_robot = dir / "robot.json";
  std::ofstream(bad_robot) << robot.dump();
  EXPECT_THROW(LoadExecuteConfig(bad_robot, AssetPath("config/execute.json")), Error);
}

TEST(ExecuteConfig, EveryFailureHasItsOwnName) {
  std::set<std::string> names;
  for (Failure f : AllFailures()) names.insert(ToString(f));
  EXPECT_EQ(names.size(), AllFailures().size());
  EXPECT_TRUE(names.count("grasp_missed") && names.count("force_limit") && names.count("unplanned_contact"));
}

}  // namespace
}  // namespace pushtamp::execute
