// runs the built pushtamp-studio as a user or ci would (skipped when it was not built)
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sys/wait.h>
#include "tests/support/test_support.h"
#include "tests/ui/ui_test_support.h"

namespace {
using pushtamp::ui::ui_tests::TempDir;
using pushtamp::ui::ui_tests::kScene;

namespace fs = std::filesystem;

using pushtamp::testing_support::RunShell;
using pushtamp::testing_support::ShellRun;

std::string Studio() {
#ifdef PUSHTAMP_STUDIO_PATH
  if (fs::exists(PUSHTAMP_STUDIO_PATH)) return PUSHTAMP_STUDIO_PATH;
#endif
  return "";
}

#define REQUIRE_STUDIO()                                            \
  const std::string studio = Studio();                              \
  ASSERT_FALSE(studio.empty()) << "pushtamp-studio not built (tests/ui/CMakeLists.txt builds it first)"

nlohmann::json LastJsonLine(const std::string& output) {
  const size_t start = output.rfind("\n{");
  return nlohmann::json::parse(start == std::string::npos ? output : output.substr(start + 1));
}

TEST(StudioCli, HeadlessWithoutScriptWritesOneScreenshotOfTheDefaultScene) {
  REQUIRE_STUDIO();
  const fs::path shot = TempDir() / "pushtamp_studio_cli_default.png";
  fs::remove(shot);
  const ShellRun r = RunShell(studio + " --headless --json --screenshot " + shot.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = LastJsonLine(r.output);
  EXPECT_EQ(j["screenshots"].size(), 1u);
  const cv::Mat img = cv::imread(shot.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 720);
}

TEST(StudioCli, MissingSceneFileIsAClearErrorNotACrash) {
  REQUIRE_STUDIO();
  const ShellRun r = RunShell(studio + " --headless --scene /nonexistent/missing_scene.json");
  EXPECT_TRUE(WIFEXITED(r.status)) << r.output;
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/missing_scene.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pushtamp-studio: error:"), std::string::npos) << r.output;
}

TEST(StudioCli, ScriptNamingAnUnknownWidgetIsAClearError) {
  REQUIRE_STUDIO();
  const fs::path script = TempDir() / "pushtamp_studio_cli_bad.json";
  std::ofstream(script) << R"({"steps": [{"do": "load_scene", "path": ")" << kScene
                        << R"("}, {"do": "click", "widget": "scene.lode"}]})";
  const ShellRun r = RunShell(studio + " --headless --script " + script.string());
  EXPECT_TRUE(WIFEXITED(r.status)) << r.output;
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.output;
  EXPECT_NE(r.output.find("steps[1]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown widget 'scene.lode'"), std::string::npos) << r.output;
}

TEST(StudioCli, ScriptWithUnknownActionFailsBeforeAnyGl) {
  REQUIRE_STUDIO();
  const fs::path script = TempDir() / "pushtamp_studio_cli_action.json";
  std::ofstream(script) << R"({"steps": [{"do": "explode"}]})";
  const ShellRun r = RunShell(studio + " --headless --script " + script.string());
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.output;
  EXPECT_NE(r.output.find("steps[0].do"), std::string::npos) << r.output;
}

// ci: the windowed app under a virtual x server renders the 30 frames asked for
TEST(StudioCli, WindowUnderXvfbRendersThirtyFrames) {
  REQUIRE_STUDIO();
  ASSERT_EQ(RunShell("command -v xvfb-run").status, 0) << "xvfb-run not installed (scripts/setup installs it)";
  const fs::path shot = TempDir() / "pushtamp_studio_cli_window.png";
  fs::remove(shot);
  const ShellRun r = RunShell("xvfb-run -a -s '-screen 0 1280x720x24' " + studio +
                              " --frames 30 --no-vsync --json --screenshot " + shot.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = LastJsonLine(r.output);
  EXPECT_EQ(j["frames"].get<int>(), 30) << r.output;
  const cv::Mat img = cv::imread(shot.string());
  ASSERT_FALSE(img.empty());
  // not a blank window: the panels put many distinct colours on screen
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_GT(hi - lo, 100);
}

}  // namespace
