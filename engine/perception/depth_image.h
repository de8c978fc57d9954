#pragma once

// a depth image as a real sensor gives it (16UC1 millimetres or 32FC1 metres, with holes and
// noise), a seeded noise model that makes rendered depth look like one, and the pusher's two
// binary images made from it without body ids (the walls are told apart by where they stand)
#include <cstdint>
#include <filesystem>

#include <opencv2/core.hpp>

#include "engine/perception/observation.h"
#include "engine/perception/observer.h"
#include "engine/render/camera.h"
#include "engine/scene/scene.h"

namespace pushtamp::perception {

// CV_16UC1 (millimetres) or CV_32FC1 (metres) -> CV_32F metres with 0 where nothing was
// measured (0, NaN, inf or negative in). throws pushtamp::Error for another type.
cv::Mat DepthToMetres(const cv::Mat& depth);
// CV_32F metres -> CV_16UC1 millimetres (rounded; 0 stays 0, beyond 65.535 m is 0)
cv::Mat DepthToMillimetres(const cv::Mat& depth_m);

// what a structured-light / stereo depth camera does to a perfect depth image (RealSense-like)
struct DepthNoiseConfig {
  double sigma_m = 0.001;            // per-pixel gaussian at 0 m ...
  double sigma_per_m2 = 0.002;       // ... plus this times depth^2 (sigma = a + b z^2)
  double hole_probability = 0.01;    // each pixel independently reads 0
  int hole_blobs = 12;               // round holes of random radius at random places
  double hole_blob_max_radius_px = 6.0;
  double edge_jump_m = 0.01;         // a pixel next to a depth jump of at least this ...
  int edge_width_px = 2;             // ... within this many pixels ...
  double edge_dropout_probability = 0.5;  // ... reads 0 with this probability
  double quantum_m = 0.001;          // depth rounded to this (0: not rounded); 16UC1 is 1 mm
};

// parse a noise config json (fields as above); errors name the file and the field
DepthNoiseConfig LoadDepthNoiseConfig(const std::filesystem::path& path);
// assets/config/depth_noise.json
DepthNoiseConfig DefaultDepthNoiseConfig();
// a noisy copy of a CV_32F metres image; the same seed gives the same image
cv::Mat AddDepthNoise(const cv::Mat& depth_m, const DepthNoiseConfig& config, std::uint64_t seed);
// what the sensor sends of a render of the depth camera (Observer::CameraFrame): its depth with
// the noise model (seeded; null: as rendered) in CV_16UC1 millimetres
cv::Mat SensorDepthMm(const render::Frame& frame, const DepthNoiseConfig* noise, std::uint64_t seed);

// the binary object and bin images (as Observer::Observe makes them from renders) from a
// measured depth image: a camera (intrinsics, size and X_WC) and the bin's nominal geometry.
// pixels are told apart by where their surface point lies: inside the bin's interior (less
// wall_clearance_m) they may be objects, on the wall footprints they may be walls. holes are
// filled from their neighbours first, and a 3 x 3 median takes the pixel noise out.
struct DepthObservationOptions {
  int rows = 100, cols = 100;
  double bin_margin_m = 0.016;
  double wall_clearance_m = 0.003;
  TopViewOptions top_view;
};
DepthObservationOptions DepthObservationOptionsOf(const ObservationConfig& config);

struct DepthObservation {
  cv::Mat objects, bin;  // CV_8U 0 / 1
  GridSpec object_grid, bin_grid;
  cv::Mat depth_m;       // the cleaned depth the images were made from (CV_32F)
};
DepthObservation ObserveDepth(const cv::Mat& depth_m, const render::Camera& camera, const scene::BinSpec& bin,
                              const DepthObservationOptions& options);

// holes (0) filled with the farthest valid pixel around them (growing windows, up to
// max_radius_px), then a 3 x 3 median of the valid pixels; what stays a hole stays 0
cv::Mat CleanDepth(const cv::Mat& depth_m, int max_radius_px = 4);

}  // namespace pushtamp::perception
