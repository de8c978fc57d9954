// runs the built `pushtamp render` as a user would (skipped when the tool was not built)
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;

using pushtamp::testing_support::RunShell;
using pushtamp::testing_support::ShellRun;

std::string Cli() {
#ifdef PUSHTAMP_CLI_PATH
  if (fs::exists(PUSHTAMP_CLI_PATH)) return PUSHTAMP_CLI_PATH;
#endif
  return "";
}

const std::string kScene = std::string(PUSHTAMP_TEST_DATA_DIR) + "/golden/scene.json";

TEST(RenderCli, WithoutAnyEglVendorItFailsCleanly) {
  ASSERT_FALSE(Cli().empty()) << "pushtamp cli not built (the top-level CMakeLists.txt always adds it)";
  const fs::path out = ::pushtamp::testing_support::TestTempDir() / "pushtamp_cli_no_gl";
  const ShellRun run = RunShell("env -u DISPLAY __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json " + Cli() +
                           " render " + kScene + " --out " + out.string());
  ASSERT_TRUE(WIFEXITED(run.status)) << "killed by a signal: " << run.output;
  EXPECT_NE(WEXITSTATUS(run.status), 0) << run.output;
  EXPECT_NE(run.output.find("no opengl 3.3 context available"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("internal error"), std::string::npos) << run.output;
}

TEST(RenderCli, WritesTheFivePngsAndJson) {
  ASSERT_FALSE(Cli().empty()) << "pushtamp cli not built (the top-level CMakeLists.txt always adds it)";
  const fs::path out = ::pushtamp::testing_support::TestTempDir() / "pushtamp_cli_render";
  fs::remove_all(out);
  const ShellRun run = RunShell("env -u DISPLAY " + Cli() + " render " + kScene + " --out " + out.string() +
                           " --size 64 --json");
  ASSERT_TRUE(WIFEXITED(run.status)) << run.output;
  ASSERT_EQ(WEXITSTATUS(run.status), 0) << run.output;
  const auto j = nlohmann::json::parse(run.output.substr(run.output.find('{')));
  EXPECT_GT(j.at("object_pixels").get<int>(), 0);
  for (const char* name : {"rgb.png", "depth.png", "objects.png", "bin.png", "view.png"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const cv::Mat depth = cv::imread((out / "depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16U);
  EXPECT_EQ(depth.cols, 640);
  // the image centre sees the bin floor 500 mm below the camera, or a cube top 50 mm above it
  const int centre_mm = depth.at<std::uint16_t>(240, 320);
  EXPECT_TRUE(std::abs(centre_mm - 500) <= 1 || std::abs(centre_mm - 450) <= 1) << centre_mm;
  const cv::Mat objects = cv::imread((out / "objects.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(objects.rows, 64);
  EXPECT_EQ(objects.cols, 64);

  const ShellRun bad = RunShell(Cli() + " render /nonexistent/s.json --out " + out.string());
  ASSERT_TRUE(WIFEXITED(bad.status));
  EXPECT_NE(WEXITSTATUS(bad.status), 0);
  EXPECT_NE(bad.output.find("/nonexistent/s.json"), std::string::npos) << bad.output;
}

}  // namespace
