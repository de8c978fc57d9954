#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

#include "engine/render/renderer.h"

namespace pushtamp::perception {

// views of a rendered frame as opencv images (copies; row 0 at the top)
cv::Mat RgbImage(const render::Frame& frame);      // CV_8UC3, rgb order
cv::Mat DepthImage(const render::Frame& frame);    // CV_32F metres, 0 = nothing
cv::Mat BodyIdImage(const render::Frame& frame);   // CV_32S ids

// the l2 norm of a - b (paper eqs. 5-6). binary images hold 0 / 1 (CV_8U), so this is the
// square root of the number of differing pixels; 0 exactly when they are equal.
// throws pushtamp::Error if sizes or types differ.
double ImageDifferenceL2(const cv::Mat& a, const cv::Mat& b);

// png export; each throws pushtamp::Error naming the file if it cannot be written
void SaveRgbPng(const std::filesystem::path& path, const cv::Mat& rgb);            // CV_8UC3 rgb
void SaveDepthPng16(const std::filesystem::path& path, const cv::Mat& depth_m);    // 16-bit millimetres, 0 = none
void SaveBinaryPng(const std::filesystem::path& path, const cv::Mat& binary);      // 0 / 1 -> 0 / 255
// read back a binary png (any non-zero pixel = 1); throws naming the file
cv::Mat LoadBinaryPng(const std::filesystem::path& path);
cv::Mat LoadRgbPng(const std::filesystem::path& path);

}  // namespace pushtamp::perception
