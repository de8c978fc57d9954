#include "ui/studio_config.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "tests/support/test_support.h"
#include "tests/ui/ui_test_support.h"

namespace pushtamp::ui {
namespace {
using ui_tests::TempDir;

namespace fs = std::filesystem;

nlohmann::json DefaultJson() {
  std::ifstream in(AssetPath("config/studio.json"));
  return nlohmann::json::parse(in);
}

fs::path WriteTemp(const nlohmann::json& j, const std::string& name) {
  const fs::path p = TempDir() / ("pushtamp_ui_" + name + ".json");
  std::ofstream(p) << j.dump(2);
  return p;
}

std::string LoadError(const nlohmann::json& j, const std::string& name) {
  try {
    LoadStudioConfig(WriteTemp(j, name));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(StudioConfig, DefaultHasEveryPanelAndColour) {
  const StudioConfig c = DefaultStudioConfig();
  EXPECT_EQ(c.width_px, 1280);
  EXPECT_EQ(c.height_px, 720);
  for (const char* p : {"scene", "plan", "viewport", "log", "observation", "push"}) {
    const PanelRect r = c.Panel(p);
    EXPECT_GT(r.w, 0.0f) << p;
    EXPECT_LE(r.x + r.w, 1.0001f) << p;
  }
  EXPECT_NEAR(c.Colour("arrow").x(), 1.0f, 1e-6);
  EXPECT_EQ(c.grid_fallback.nx, 21);
  EXPECT_EQ(c.grid_fallback.ny, 31);
  EXPECT_THROW(c.Colour("no_such_colour"), Error);
}

TEST(StudioConfig, MissingColourNamesTheField) {
  nlohmann::json j = DefaultJson();
  j["colours"].erase("arrow");
  const std::string e = LoadError(j, "no_arrow");
  EXPECT_NE(e.find("colours.arrow"), std::string::npos) << e;
  EXPECT_NE(e.find("pushtamp_ui_no_arrow.json"), std::string::npos) << e;
}

TEST(StudioConfig, PanelOutsideTheDisplayIsRejected) {
  nlohmann::json j = DefaultJson();
  j["layout"]["log"] = {0.5, 0.5, 0.7, 0.2};
  const std::string e = LoadError(j, "bad_panel");
  EXPECT_NE(e.find("layout.log"), std::string::npos) << e;
}

TEST(StudioConfig, ColourOutOfRangeIsRejected) {
  nlohmann::json j = DefaultJson();
  j["colours"]["grid"] = {0.2, 2.0, 0.2, 1.0};
  const std::string e = LoadError(j, "bad_colour");
  EXPECT_NE(e.find("colours.grid"), std::string::npos) << e;
}

}  // namespace
}  // namespace pushtamp::ui
