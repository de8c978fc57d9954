#pragma once

// cube poses (x, y, yaw) from a depth image, for the solver: the cubes' tops are found on a fine
// top-down grid, blobs are cut into squares of the known edge (touching cubes make one blob),
// and each square's pose is fitted to the blob
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/perception/depth_image.h"
#include "engine/render/camera.h"
#include "engine/scene/scene.h"

namespace pushtamp::perception {

struct CubeEstimatorConfig {
  double edge_m = 0.05;              // the known cube edge
  double floor_z_m = 0.0;            // the cubes stand on this plane
  double resolution_m = 0.001;       // cell size of the top-face grid
  double top_tolerance_m = 0.004;    // a cell is a cube top where the surface seen is this close to the top height
  int open_px = 5;                   // a square opening takes out speckle and thin strips (wall faces)
  double min_area_fraction = 0.35;   // smaller blobs (of one face) are noise, not cubes
  int refine_levels = 5;             // halvings of the pose steps when fitting squares to a blob
  double refine_position_px = 2.0;   // first step of the fit, cells
  double refine_yaw_rad = 0.07;      // first step of the fit
  // what a solver planning on these estimates keeps clear on top of its own clearances (shipped: 0;
  // the 95th percentile of the position error, 1.6 mm, measured worse: docs/hybrid.md)
  double planning_clearance_m = 0.0;
};

// assets/config/depth_noise.json's "cube_estimator" (edge_m from scene_defaults.json's
// block_edge_m when the file leaves it out); errors name the file and the field
CubeEstimatorConfig LoadCubeEstimatorConfig(const std::filesystem::path& path, double default_edge_m);
CubeEstimatorConfig DefaultCubeEstimatorConfig();

struct CubePose {
  Eigen::Vector2d p_WB_xy_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;  // in [-pi/4, pi/4): a cube looks the same turned by 90 degrees
  int blob = -1;         // which blob of the top mask it was cut from
  int blob_cubes = 1;    // how many cubes that blob held
  double coverage = 0.0; // fraction of the fitted square's cells that the mask holds
};

struct CubeEstimate {
  std::vector<CubePose> cubes;
  cv::Mat top_mask;      // CV_8U 0 / 1 over the bin interior at resolution_m (col: x, row: y)
  int blobs = 0;
};

// from a depth image in metres (CleanDepth's output is best: holes filled, noise taken out)
CubeEstimate EstimateCubes(const cv::Mat& depth_m, const render::Camera& camera, const scene::BinSpec& bin,
                           const CubeEstimatorConfig& config);

// the scene the solver gets: like_scene's bin, walls, plate and robot, and one cube per pose
// (block_0 ...) with the mass and friction of block (edge from the config, standing on the floor)
scene::Scene SceneFromCubes(const scene::Scene& like_scene, const std::vector<CubePose>& cubes, const scene::Box& block,
                            const CubeEstimatorConfig& config);

// everything from one raw depth image (16UC1 mm or 32FC1 m): the pusher's binary images, the
// cubes and the scene for the solver, and how long it took
struct SceneEstimate {
  DepthObservation observation;
  CubeEstimate cubes;
  scene::Scene scene;
  double observe_s = 0.0, estimate_s = 0.0;
};
SceneEstimate EstimateScene(const cv::Mat& depth, const render::Camera& camera, const scene::Scene& like_scene,
                            const scene::Box& block, const DepthObservationOptions& observation,
                            const CubeEstimatorConfig& config);

// estimated cubes matched to the true ones (nearest first, within edge / 2)
struct CubeMatch {
  int truth = -1, estimate = -1;
  double position_error_m = 0.0, yaw_error_rad = 0.0;  // yaw modulo 90 degrees
};
struct CubeMatching {
  std::vector<CubeMatch> matches;
  std::vector<int> missed;  // true cubes with no estimate
  std::vector<int> extra;   // estimates with no true cube
};
CubeMatching MatchCubes(const std::vector<scene::Box>& truth, const std::vector<CubePose>& estimate, double max_distance_m);

// the yaw of a box about z, folded into [-pi/4, pi/4)
double CubeYawRad(const scene::Box& box);
double FoldQuarterTurn(double yaw_rad);

}  // namespace pushtamp::perception
