// sensor depth in, the pusher's binary images out: formats, the noise model, hole filling, and
// images from noisy depth without body ids close to the rendered ones
#include "engine/perception/depth_image.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/scene/scene_generators.h"
#include "tests/render/gl_fixture.h"

namespace pushtamp::perception {
namespace {

TEST(DepthToMetres, ReadsMillimetresAndMetresAndMarksBadPixelsAsHoles) {
  cv::Mat mm = (cv::Mat_<std::uint16_t>(1, 3) << 0, 450, 1234);
  const cv::Mat a = DepthToMetres(mm);
  EXPECT_EQ(a.type(), CV_32F);
  EXPECT_EQ(a.at<float>(0, 0), 0.0f);
  EXPECT_NEAR(a.at<float>(0, 1), 0.45f, 1e-6);
  EXPECT_NEAR(a.at<float>(0, 2), 1.234f, 1e-6);
  cv::Mat m = (cv::Mat_<float>(1, 4) << std::numeric_limits<float>::quiet_NaN(), -1.0f, 0.5f,
               std::numeric_limits<float>::infinity());
  const cv::Mat b = DepthToMetres(m);
  EXPECT_EQ(b.at<float>(0, 0), 0.0f);
  EXPECT_EQ(b.at<float>(0, 1), 0.0f);
  EXPECT_EQ(b.at<float>(0, 2), 0.5f);
  EXPECT_EQ(b.at<float>(0, 3), 0.0f);
  EXPECT_THROW(DepthToMetres(cv::Mat(2, 2, CV_8U)), Error);
  EXPECT_THROW(DepthToMetres(cv::Mat()), Error);
  // and back: 1 mm steps
  EXPECT_EQ(DepthToMillimetres(a).at<std::uint16_t>(0, 2), 1234);
}

TEST(DepthNoise, IsSeededAndMakesHolesAndNoise) {
  cv::Mat clean(120, 160, CV_32F, cv::Scalar(0.5f));
  clean(cv::Rect(40, 40, 40, 40)).setTo(0.45f);  // a step edge
  const DepthNoiseConfig config = DefaultDepthNoiseConfig();
  const cv::Mat a = AddDepthNoise(clean, config, 7), b = AddDepthNoise(clean, config, 7), c = AddDepthNoise(clean, config, 8);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  const int holes = static_cast<int>(a.total()) - cv::countNonZero(a);
  EXPECT_GT(holes, 0.005 * a.total());
  // the pixels left are near the truth, quantised to 1 mm
  cv::Mat diff;
  cv::absdiff(a, clean, diff);
  diff.setTo(0.0f, a == 0.0f);
  EXPECT_LT(cv::norm(diff, cv::NORM_INF), 0.01);
  EXPECT_GT(cv::norm(diff, cv::NORM_L1) / cv::countNonZero(a), 0.0003);
  for (int u = 0; u < 160; ++u) {
    const double mm = a.at<float>(60, u) * 1000.0;
    EXPECT_NEAR(mm, std::round(mm), 1e-3);
  }
}

TEST(DepthNoise, DropsPixelsAtDepthJumps) {
  cv::Mat clean(100, 100, CV_32F, cv::Scalar(0.5f));
  clean(cv::Rect(0, 0, 50, 100)).setTo(0.45f);
  DepthNoiseConfig config;
  config.sigma_m = config.sigma_per_m2 = 0.0;
  config.hole_probability = 0.0;
  config.hole_blobs = 0;
  config.edge_dropout_probability = 1.0;
  const cv::Mat a = AddDepthNoise(clean, config, 1);
  for (int v = 0; v < 100; ++v) {
    EXPECT_EQ(a.at<float>(v, 49), 0.0f);
    EXPECT_EQ(a.at<float>(v, 50), 0.0f);
    EXPECT_GT(a.at<float>(v, 45), 0.0f);
    EXPECT_GT(a.at<float>(v, 55), 0.0f);
  }
}

TEST(DepthNoise, ConfigErrorsNameTheField) {
  const std::string path = ::testing::TempDir() + "bad_noise.json";
  std::string text = ReadTextFile(AssetPath("config/depth_noise.json"));
  text.replace(text.find("\"hole_probability\": 0.01"), 24, "\"hole_probability\": 1.5");
  WriteTextFileAtomic(path, text);
  try {
    LoadDepthNoiseConfig(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("depth_noise.hole_probability"), std::string::npos) << e.what();
  }
}

TEST(CleanDepth, FillsSmallHolesAndKeepsEdges) {
  cv::Mat d(60, 60, CV_32F, cv::Scalar(0.5f));
  d(cv::Rect(0, 0, 30, 60)).setTo(0.45f);
  d(cv::Rect(10, 10, 3, 3)).setTo(0.0f);
  d(cv::Rect(45, 45, 2, 2)).setTo(0.0f);
  const cv::Mat c = CleanDepth(d);
  EXPECT_EQ(cv::countNonZero(c), 3600);
  EXPECT_NEAR(c.at<float>(11, 11), 0.45f, 1e-6);
  EXPECT_NEAR(c.at<float>(45, 45), 0.5f, 1e-6);
  EXPECT_NEAR(c.at<float>(30, 28), 0.45f, 1e-6);
  EXPECT_NEAR(c.at<float>(30, 31), 0.5f, 1e-6);
}

// the binary images from noisy sensor depth (no body ids) against the rendered ones
TEST(ObserveDepth, NoisyDepthGivesTheRenderedImagesUpToOutlines) {
  render::testing::SharedContext();
  Observer observer(DefaultObservationConfig());
  for (int seed = 1; seed <= 3; ++seed) {
    const scene::Scene s = scene::GenerateInterlock(6, seed, scene::DefaultGeneratorConfig());
    const Observation rendered = observer.Observe(s);
    const cv::Mat noisy = AddDepthNoise(DepthImage(observer.CameraFrame(s)), DefaultDepthNoiseConfig(), seed);
    const DepthObservation o = ObserveDepth(DepthToMetres(DepthToMillimetres(noisy)), observer.config().camera, s.bin,
                                            DepthObservationOptionsOf(observer.config()));
    const int set = cv::countNonZero(rendered.objects);
    cv::Mat diff;
    cv::bitwise_xor(rendered.objects, o.objects, diff);
    EXPECT_LE(cv::countNonZero(diff), 0.12 * set) << "seed " << seed;
    // every differing cell lies on an outline of the rendered image
    cv::Mat grown, shrunk;
    cv::dilate(rendered.objects, grown, cv::Mat());
    cv::erode(rendered.objects, shrunk, cv::Mat());
    const cv::Mat outline = grown - shrunk;
    cv::Mat off_outline;
    cv::bitwise_and(diff, ~outline & 1, off_outline);
    EXPECT_LE(cv::countNonZero(off_outline), 3) << "seed " << seed;
    // the walls: no more than a ring of edge cells apart
    cv::Mat bin_diff;
    cv::bitwise_xor(rendered.bin, o.bin, bin_diff);
    EXPECT_LE(cv::countNonZero(bin_diff), 0.15 * cv::countNonZero(rendered.bin)) << "seed " << seed;
    EXPECT_GT(cv::countNonZero(o.bin), 0.8 * cv::countNonZero(rendered.bin));
  }
}

TEST(ObserveDepth, RejectsAnImageOfAnotherSize) {
  const ObservationConfig config = DefaultObservationConfig();
  EXPECT_THROW(ObserveDepth(cv::Mat(10, 10, CV_32F, cv::Scalar(0.5f)), config.camera, scene::BinSpec{},
                            DepthObservationOptionsOf(config)),
               Error);
}

}  // namespace
}  // namespace pushtamp::perception
