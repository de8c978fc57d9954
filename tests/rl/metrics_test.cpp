#include "engine/rl/metrics.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::rl {
namespace {

namespace fs = std::filesystem;

TEST(Metrics, CsvHasAHeaderAndOneRowPerUpdateAndAppendsOnResume) {
  const fs::path p = ::pushtamp::testing_support::TestTempDir() / "pushtamp_rl_metrics_test.csv";
  UpdateMetrics m;
  m.update = 1;
  m.global_step = 256;
  m.mean_return = 21.5;
  m.ppo.approx_kl = 0.01;
  {
    MetricsCsv csv(p, false);
    csv.write(m);
    m.update = 2;
    csv.write(m);
  }
  {
    MetricsCsv csv(p, true);
    m.update = 3;
    csv.write(m);
  }
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[0], MetricsCsv::header());
  EXPECT_EQ(lines[1].rfind("1,256,", 0), 0U);
  EXPECT_EQ(lines[3].rfind("3,256,", 0), 0U);
  // every row has one value per column
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  for (const std::string& l : lines) EXPECT_EQ(commas(l), commas(lines[0]));
  for (const char* col : {"mean_return", "mean_length", "entropy", "approx_kl", "clip_fraction", "value_loss",
                          "steps_per_s"}) {
    EXPECT_NE(lines[0].find(col), std::string::npos) << col;
  }
}

TEST(Metrics, NiceTicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(NiceTicks(0, 98048), (std::vector<double>{0, 20000, 40000, 60000, 80000}));
  EXPECT_EQ(NiceTicks(0, 1), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const std::vector<double> t = NiceTicks(-3, 475);
  EXPECT_EQ(t.front(), 0);
  EXPECT_EQ(t.back(), 400);
}

TEST(Metrics, LearningCurveIsAPngOfTheRequestedSize) {
  const fs::path p = ::pushtamp::testing_support::TestTempDir() / "pushtamp_rl_curve_test.png";
  fs::remove(p);
  PlotOptions o;
  o.title = "test";
  o.y_label = "return";
  o.threshold = 475;
  PlotLearningCurve(p, {0, 100, 200, 300}, {10, 50, 300, 490}, o);
  std::ifstream in(p, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), 24);
  ASSERT_TRUE(in);
  EXPECT_EQ(head[1], 'P');
  EXPECT_EQ(head[2], 'N');
  EXPECT_EQ(head[3], 'G');
  const auto be32 = [&](int at) { return (head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) | head[at + 3]; };
  EXPECT_EQ(be32(16), 900);  // ihdr width
  EXPECT_EQ(be32(20), 560);  // ihdr height
  EXPECT_GT(fs::file_size(p), 5000U);  // more than a blank page: axes, text and the curve
  EXPECT_THROW(PlotLearningCurve(p, {0, 1}, {0}, o), Error);
}

TEST(Metrics, ProgressBarShowsFractionCountsAndEta) {
  std::ostringstream out;
  ProgressBar bar(out, 200, true, 10);
  EXPECT_EQ(bar.render(50, "return 12.0", 10.0), "[##........]  25% 50/200 | return 12.0 | eta 30s");
  EXPECT_EQ(bar.render(200, "", 10.0), "[##########] 100% 200/200");
  bar.update(100, "x");
  bar.finish();
  EXPECT_EQ(out.str().front(), '\r');
  EXPECT_EQ(out.str().back(), '\n');
  std::ostringstream silent;
  ProgressBar off(silent, 10, false);
  off.update(5, "x");
  off.finish();
  EXPECT_TRUE(silent.str().empty());
}

}  // namespace
}  // namespace pushtamp::rl
