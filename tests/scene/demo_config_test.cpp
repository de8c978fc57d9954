#include "engine/scene/demo_config.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::scene {
namespace {

std::filesystem::path Write(const std::string& name, const std::string& text) {
  const std::filesystem::path p = testing_support::ProcessTempDir("demo_config_test") / name;
  std::ofstream(p) << text;
  return p;
}

// the message of the error the file gives, "" when it loads
std::string DemoConfigErrorOf(const std::string& text) {
  try {
    LoadDemoConfig(Write("demo.json", text));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DemoConfig, TheAssetLoads) {
  const DemoConfig c = DefaultDemoConfig();
  EXPECT_EQ(c.generator, "interlock");
  EXPECT_EQ(c.blocks, 5);
  EXPECT_EQ(c.seed, 0u);
  EXPECT_GT(c.settle_s, 0.0);
  EXPECT_GT(c.budget_s, 0.0);
}

TEST(DemoConfig, BudgetIsOptional) {
  const DemoConfig c = LoadDemoConfig(Write("b.json", R"({"generator": "uniform", "blocks": 3, "seed": 7, "settle_s": 0.5})"));
  EXPECT_EQ(c.generator, "uniform");
  EXPECT_EQ(c.blocks, 3);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.budget_s, 20.0);
}

TEST(DemoConfig, BadFieldsAreNamed) {
  const std::string ok = R"("generator": "interlock", "settle_s": 1.0)";
  EXPECT_NE(DemoConfigErrorOf(R"({"generator": "spiral", "blocks": 5, "seed": 0, "settle_s": 1.0})").find("'generator'"), std::string::npos);
  EXPECT_NE(DemoConfigErrorOf("{" + ok + R"(, "blocks": 0, "seed": 0})").find("'blocks'"), std::string::npos);
  EXPECT_NE(DemoConfigErrorOf("{" + ok + R"(, "blocks": 4294967301, "seed": 0})").find("'blocks'"), std::string::npos);
  EXPECT_NE(DemoConfigErrorOf("{" + ok + R"(, "blocks": 5, "seed": -1})").find("'seed'"), std::string::npos);
  EXPECT_NE(DemoConfigErrorOf(R"({"generator": "interlock", "blocks": 5, "seed": 0, "settle_s": 1e9})").find("'settle_s'"),
            std::string::npos);
  EXPECT_NE(DemoConfigErrorOf("{" + ok + R"(, "blocks": 5, "seed": 0, "budget_s": 0})").find("'budget_s'"), std::string::npos);
  EXPECT_NE(DemoConfigErrorOf("{" + ok + R"(, "blocks": 5})").find("demo.json"), std::string::npos);
}

}  // namespace
}  // namespace pushtamp::scene
