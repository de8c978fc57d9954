#include "engine/record/recording.h"

#include <string>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/record/record_support.h"

namespace pushtamp::record {
namespace {

using testing::ErrorOf;

TEST(Recording, TeleopOptionsRoundTripAndOutOfRangeOnesAreNamed) {
  teleop::TeleopOptions o;
  o.speed_fraction = 0.25;
  o.settle_steps = 3;
  o.ik.max_iterations = 50;
  o.collision_force_n = 45.0;
  const teleop::TeleopOptions back = TeleopOptionsFromJson(ToJson(o), "demo.bag");
  EXPECT_EQ(back.speed_fraction, 0.25);
  EXPECT_EQ(back.settle_steps, 3);
  EXPECT_EQ(back.ik.max_iterations, 50);
  EXPECT_EQ(back.collision_force_n, 45.0);
  EXPECT_EQ(back.ik.max_attempts, o.ik.max_attempts);
  // a replay would step, settle or iterate as long as these say: bounded, before the int casts
  auto bad = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json j = ToJson(o);
    if (key.rfind("ik.", 0) == 0) {
      j["ik"][key.substr(3)] = value;
    } else {
      j[key] = value;
    }
    return ErrorOf([&] { TeleopOptionsFromJson(j, "demo.bag"); });
  };
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"settle_steps", -1}, {"settle_steps", 4294967296LL}, {"speed_fraction", 1e-300},
           {"release_settle_s", 1e300}, {"collision_force_n", -1.0}, {"ik.max_attempts", 0}, {"ik.max_iterations", 10000000}}) {
    const std::string e = bad(key, value);
    EXPECT_NE(e.find("demo.bag"), std::string::npos) << key << ": " << e;
    EXPECT_NE(e.find("teleop_options." + key), std::string::npos) << key << ": " << e;
  }
}

}  // namespace
}  // namespace pushtamp::record
