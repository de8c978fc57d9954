#include "engine/perception/images.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::perception {
namespace {

namespace fs = std::filesystem;

TEST(ImageDifference, IsTheSquareRootOfTheNumberOfDifferingPixels) {
  cv::Mat a = cv::Mat::zeros(100, 100, CV_8U);
  cv::Mat b = a.clone();
  EXPECT_EQ(ImageDifferenceL2(a, b), 0.0);
  b.at<std::uint8_t>(3, 4) = 1;
  EXPECT_DOUBLE_EQ(ImageDifferenceL2(a, b), 1.0);
  b(cv::Rect(10, 10, 2, 2)) = 1;  // 4 more
  EXPECT_DOUBLE_EQ(ImageDifferenceL2(a, b), std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(ImageDifferenceL2(b, a), std::sqrt(5.0));
  EXPECT_THROW(ImageDifferenceL2(a, cv::Mat::zeros(100, 99, CV_8U)), Error);
  EXPECT_THROW(ImageDifferenceL2(a, cv::Mat::zeros(100, 100, CV_32F)), Error);
}

TEST(Png, BinaryDepthAndRgbRoundTrip) {
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "pushtamp_png_test";
  fs::create_directories(dir);
  cv::Mat binary = cv::Mat::zeros(20, 30, CV_8U);
  binary(cv::Rect(5, 5, 10, 3)) = 1;
  SaveBinaryPng(dir / "b.png", binary);
  const cv::Mat raw = cv::imread((dir / "b.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.at<std::uint8_t>(6, 6), 255);  // viewable: objects white
  EXPECT_EQ(ImageDifferenceL2(LoadBinaryPng(dir / "b.png"), binary), 0.0);

  cv::Mat depth(2, 3, CV_32F);
  depth.at<float>(0, 0) = 0.5f;
  depth.at<float>(0, 1) = 0.4504f;
  depth.at<float>(0, 2) = 0.0f;  // nothing seen
  depth.at<float>(1, 0) = 70.0f;  // beyond 16 bits of mm: clamped
  depth.at<float>(1, 1) = 0.0015f;
  depth.at<float>(1, 2) = std::nanf("");
  SaveDepthPng16(dir / "d.png", depth);
  const cv::Mat mm = cv::imread((dir / "d.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16U);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 500);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 1), 450);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 2), 0);
  EXPECT_EQ(mm.at<std::uint16_t>(1, 0), 65535);
  EXPECT_EQ(mm.at<std::uint16_t>(1, 1), 2);
  EXPECT_EQ(mm.at<std::uint16_t>(1, 2), 0);

  cv::Mat rgb(4, 4, CV_8UC3, cv::Scalar(10, 20, 30));
  SaveRgbPng(dir / "c.png", rgb);
  const cv::Mat back = LoadRgbPng(dir / "c.png");
  EXPECT_EQ(back.at<cv::Vec3b>(1, 1), cv::Vec3b(10, 20, 30));
}

TEST(Png, UnwritablePathOrWrongTypeNamesTheFile) {
  const cv::Mat binary = cv::Mat::zeros(4, 4, CV_8U);
  try {
    SaveBinaryPng("/nonexistent/dir/objects.png", binary);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/objects.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SaveDepthPng16(::pushtamp::testing_support::TestTempDir() / "x.png", binary), Error);
  EXPECT_THROW(SaveRgbPng(::pushtamp::testing_support::TestTempDir() / "x.png", binary), Error);
  EXPECT_THROW(LoadBinaryPng("/nonexistent/golden.png"), Error);
}

}  // namespace
}  // namespace pushtamp::perception
