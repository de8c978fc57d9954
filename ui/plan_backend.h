#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/scene/scene.h"

namespace pushtamp::ui {

// one action of a tamp plan as the plan panel lists it
struct PlanAction {
  std::string name;                    // e.g. "pick"
  std::vector<std::string> arguments;  // e.g. {"block_2", "g0", "q3"}
  bool has_grasp = false;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // gripper pose at the grasp
  bool has_pose = false;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // the object's placed pose
  std::string object;
  std::vector<Eigen::VectorXd> trajectory;  // full robot positions, in order
};

struct Plan {
  std::vector<PlanAction> actions;
  std::string summary;
};

// the studio's view of the tamp solver; the adapter is compiled in once engine/tamp exists
class PlanBackend {
 public:
  virtual ~PlanBackend() = default;
  virtual bool available() const = 0;
  virtual std::string status() const = 0;
  // throws pushtamp::Error when unavailable; a plan with no actions = no solution found
  virtual Plan Solve(const scene::Scene& scene) = 0;
};

std::unique_ptr<PlanBackend> MakePlanBackend();

}  // namespace pushtamp::ui
