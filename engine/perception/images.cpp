#include "engine/perception/images.h"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/common/error.h"
#include "engine/common/png.h"

namespace pushtamp::perception {

namespace {

void CheckFrame(const render::Frame& frame, size_t have, size_t per_pixel, const char* what) {
  const size_t need = static_cast<size_t>(frame.width_px) * frame.height_px * per_pixel;
  if (have != need) {
    throw Error(std::string("frame has no ") + what + " image (read it with FrameParts)");
  }
}

void Write(const std::filesystem::path& path, const cv::Mat& image, PngFormat format) {
  WritePng(path, image.cols, image.rows, format, image.data, static_cast<int64_t>(image.step));
}

}  // namespace

cv::Mat RgbImage(const render::Frame& frame) {
  CheckFrame(frame, frame.rgb.size(), 3, "rgb");
  return cv::Mat(frame.height_px, frame.width_px, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data())).clone();
}

cv::Mat DepthImage(const render::Frame& frame) {
  CheckFrame(frame, frame.depth_m.size(), 1, "depth");
  return cv::Mat(frame.height_px, frame.width_px, CV_32F, const_cast<float*>(frame.depth_m.data())).clone();
}

cv::Mat BodyIdImage(const render::Frame& frame) {
  CheckFrame(frame, frame.body_id.size(), 1, "body-id");
  return cv::Mat(frame.height_px, frame.width_px, CV_32S, const_cast<std::uint32_t*>(frame.body_id.data())).clone();
}

double ImageDifferenceL2(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) {
    throw Error("image difference: images differ in size or type (" + std::to_string(a.cols) + "x" +
                std::to_string(a.rows) + " vs " + std::to_string(b.cols) + "x" + std::to_string(b.rows) + ")");
  }
  if (a.empty()) return 0.0;
  return cv::norm(a, b, cv::NORM_L2);
}

void SaveRgbPng(const std::filesystem::path& path, const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3) throw FileError(path.string(), "rgb png needs an 8-bit 3-channel image");
  Write(path, rgb, PngFormat::kRgb8);
}

void SaveDepthPng16(const std::filesystem::path& path, const cv::Mat& depth_m) {
  if (depth_m.type() != CV_32F) throw FileError(path.string(), "depth png needs a CV_32F image in metres");
  cv::Mat mm(depth_m.size(), CV_16U);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* in = depth_m.ptr<float>(r);
    auto* out = mm.ptr<std::uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double v = std::isfinite(in[c]) && in[c] > 0.0f ? std::round(1000.0 * in[c]) : 0.0;
      out[c] = static_cast<std::uint16_t>(std::min(v, 65535.0));
    }
  }
  Write(path, mm, PngFormat::kGray16);
}

void SaveBinaryPng(const std::filesystem::path& path, const cv::Mat& binary) {
  if (binary.type() != CV_8U) throw FileError(path.string(), "binary png needs a CV_8U image of 0 / 1");
  cv::Mat out;
  binary.convertTo(out, CV_8U, 255.0);
  Write(path, out, PngFormat::kGray8);
}

cv::Mat LoadBinaryPng(const std::filesystem::path& path) {
  PngImage png = ReadPng(path, PngFormat::kGray8);
  cv::Mat image(png.height_px, png.width_px, CV_8U, png.bytes.data());
  cv::Mat binary = image > 0;  // 0 / 255
  binary /= 255;
  return binary;
}

cv::Mat LoadRgbPng(const std::filesystem::path& path) {
  PngImage png = ReadPng(path, PngFormat::kRgb8);
  return cv::Mat(png.height_px, png.width_px, CV_8UC3, png.bytes.data()).clone();
}

}  // namespace pushtamp::perception
