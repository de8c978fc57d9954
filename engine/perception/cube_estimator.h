#pragma once

// cube poses (x, y, yaw, level) from a depth image, for the solver: the cubes' tops are found on a
// fine top-down grid at every height a flat cube can have its top (floor + k edges, k = 1, 2, ...),
// blobs are cut into squares of the known edge (touching cubes make one blob), and each square's
// pose is fitted to the blob. levels are taken from the highest down: a lower level's cells that a
// higher cube hides count as possibly cube, so a cube partly under another is still fitted, and a
// higher cube with nothing seen under it gets a cube hidden right under it. not handled: a cube
// not lying flat (tilted, leaning on another or on a wall) has no flat top at any level; it is
// missed or mis-fitted (docs/ros.md)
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
  // what the solver's lift rule adds to its pressed gap and its peel on these estimates
  // (tamp::TampConfig::lift_press_gap_m): cubes an estimate puts apart may touch (1 mm: on the
  // authors' scenes 69 of 100 learned runs at 0, 80 at 1 mm, docs/hybrid.md)
  double lift_press_clearance_m = 0.001;
  // stacked cubes: tops are looked for at floor + k edges for k = 1 .. max_levels (1: the floor only)
  int max_levels = 3;
  // a lower level's cells are possibly cube (hidden) where the camera sees something higher and a
  // higher cube's footprint, grown by this margin (its perspective shadow), covers them
  double occlusion_margin_m = 0.01;
  // a partly hidden cube is fitted only where it explains at least this fraction of a face of
  // seen top cells more than the fit without it
  double min_visible_fraction = 0.15;
};

// assets/config/depth_noise.json's "cube_estimator" (edge_m from scene_defaults.json's
// block_edge_m when the file leaves it out); errors name the file and the field
CubeEstimatorConfig LoadCubeEstimatorConfig(const std::filesystem::path& path, double default_edge_m);
CubeEstimatorConfig DefaultCubeEstimatorConfig();

struct CubePose {
  Eigen::Vector2d p_WB_xy_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;  // in [-pi/4, pi/4): a cube looks the same turned by 90 degrees
  int level = 1;         // its top at floor + level edges: 1 stands on the floor, 2 on a cube, ...
  int blob = -1;         // which blob of its level's top mask it was cut from (numbered over all levels)
  int blob_cubes = 1;    // how many cubes that blob held
  double coverage = 0.0; // fraction of the fitted square's cells that the mask holds (seen or hidden)
  bool hidden = false;   // nothing of it seen: a higher cube stands on it and nothing else is under that one
};

// the centre of an estimated cube in the world: its (x, y) and the middle of its level
Eigen::Vector3d CubeCentre(const CubePose& cube, const CubeEstimatorConfig& config);

struct CubeEstimate {
  std::vector<CubePose> cubes;
  cv::Mat top_mask;      // CV_8U 0 / 1 over the bin interior at resolution_m (col: x, row: y): the cube tops seen, every level
  std::vector<cv::Mat> level_masks;   // [k - 1]: the tops seen at level k (as top_mask)
  std::vector<cv::Mat> hidden_masks;  // [k - 1]: level k's cells a higher cube hides (empty Mat where none is higher)
  int blobs = 0;
};

// from a depth image in metres (CleanDepth's output is best: holes filled, noise taken out)
CubeEstimate EstimateCubes(const cv::Mat& depth_m, const render::Camera& camera, const scene::BinSpec& bin,
                           const CubeEstimatorConfig& config);

// the scene the solver gets: like_scene's bin, walls, plate and robot, and one cube per pose
// (block_0 ...) with the mass and friction of block (edge from the config, at its level: on the
// floor, or on the cube under it)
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

// estimated cubes matched to the true ones (nearest in x, y first, within max_distance_m); with
// heights, a pair whose centres' heights (CubeCentre) differ by more than max_distance_m is no match
struct CubeMatch {
  int truth = -1, estimate = -1;
  double position_error_m = 0.0, yaw_error_rad = 0.0;  // yaw modulo 90 degrees
};
struct CubeMatching {
  std::vector<CubeMatch> matches;
  std::vector<int> missed;  // true cubes with no estimate
  std::vector<int> extra;   // estimates with no true cube
};
CubeMatching MatchCubes(const std::vector<scene::Box>& truth, const std::vector<CubePose>& estimate, double max_distance_m,
                        const CubeEstimatorConfig* heights = nullptr);

// the yaw of a box about z, folded into [-pi/4, pi/4)
double CubeYawRad(const scene::Box& box);
double FoldQuarterTurn(double yaw_rad);

}  // namespace pushtamp::perception
