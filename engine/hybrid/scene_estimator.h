#pragma once

// what the hybrid planner believes: the seam between the true scene (bullet's, where every push
// and the plan's execution run) and the scene the solver and the pusher plan on. the default is
// the truth itself; DepthEstimator estimates the scene from a rendered noisy depth image of the
// truth (engine/perception, as pushtamp perceive does), with a new image each time
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "engine/perception/cube_estimator.h"
#include "engine/perception/depth_image.h"
#include "engine/pusher/push_oracle.h"
#include "engine/scene/scene.h"

namespace pushtamp::hybrid {

class SceneEstimator {
 public:
  virtual ~SceneEstimator() = default;
  // the scene to plan on, seen from the true one. its cubes carry the names of the true cubes they
  // stand for (a cube of the truth with no namesake was missed; a name the truth lacks is a cube
  // seen that is not there)
  virtual scene::Scene Estimate(const scene::Scene& truth) = 0;
  // "depth", ...: what evaluate and the hybrid json report as --observe
  virtual std::string name() const = 0;
};

// one estimate (or a run's worst) against the truth, cube by cube by name
struct PoseErrors {
  int cubes = 0;                        // true cubes
  int missed = 0;                       // true cubes the estimate lacks
  int extra = 0;                        // estimated cubes with no true namesake
  double max_position_error_m = 0.0;    // largest distance of a cube's centre from its true one
  // largest rotation from the true cube, over the cube's 24 symmetric frames (a cube turned a
  // quarter looks the same): the yaw error for cubes standing on the floor
  double max_rotation_error_rad = 0.0;
  bool complete() const { return missed == 0 && extra == 0; }
  // the worse of the two in every field
  void Include(const PoseErrors& other);
};
PoseErrors ComparePoses(const scene::Scene& truth, const scene::Scene& estimate);

// why an estimate is incomplete, cube by cube (empty when it is complete): each true cube it lacks
// with what the truth shows of it (flat on the floor, flat on a cube at level k, or tilted by how
// much, the estimator fitting flat tops only), and each cube seen that is not there with where it
// was seen, as "block_3 missed: tilted 0.412 rad with its centre 38 mm up (the estimator fits
// flat tops only); ..." (no commas: evaluate writes it into a csv cell)
std::string DescribeMisses(const scene::Scene& truth, const scene::Scene& estimate);

// the frame of the cube's 24 symmetric ones (q_WB times a rotation of the cube onto itself)
// nearest to q_near, and the angle left between them
Eigen::Quaterniond NearestCubeFrame(const Eigen::Quaterniond& q_WB, const Eigen::Quaterniond& q_near, double* angle_rad = nullptr);

// pushtamp perceive's pipeline on each call: the oracle's depth camera renders the true scene, the
// sensor noise model (seed * 1000003 + image index) and the cube estimator (perception::EstimateScene)
// give the cubes, the rest of the scene (bin, walls, plate, robot) is the truth's. each estimated cube
// matched to a true one (perception::MatchCubes, within half an edge) takes its name and the symmetric
// frame nearest its own, so bullet's execution can find it; an unmatched one is named unexplained_<k>
class DepthEstimator : public SceneEstimator {
 public:
  // assets/config/depth_noise.json's noise and estimator
  DepthEstimator(pusher::PushOracle& oracle, std::uint64_t seed);
  DepthEstimator(pusher::PushOracle& oracle, std::uint64_t seed, const perception::DepthNoiseConfig& noise,
                 const perception::CubeEstimatorConfig& estimator);
  scene::Scene Estimate(const scene::Scene& truth) override;
  std::string name() const override { return "depth"; }
  int images() const { return images_; }

 private:
  pusher::PushOracle& oracle_;
  std::uint64_t seed_;
  perception::DepthNoiseConfig noise_;
  perception::CubeEstimatorConfig estimator_;
  int images_ = 0;
};

}  // namespace pushtamp::hybrid
