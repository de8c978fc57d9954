#pragma once

#include "engine/common/rotation.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/world.h"

namespace pushtamp::motion {

// a world with the default robot and an interlock scene, and a checker over it
struct MotionFixture {
  robot::RobotModel model = robot::RobotModel::LoadDefault();
  scene::Scene scene = scene::GenerateInterlock(4, 3, scene::DefaultGeneratorConfig());
  sim::World world{scene, &model.tree};
  MotionConfig config = DefaultMotionConfig();
  Eigen::VectorXd q_start =
      model.FullPositions((Eigen::VectorXd(7) << 0, 0, 0, -0.5, 0, 0.5, 0).finished(), 0.0);
  RobotCollisionChecker checker{model, world, config, q_start};
  robot::InverseKinematics ik{model.tree, model.base_link, model.tool_link};

  // a collision-free configuration with the tool top-down at p_W
  Eigen::VectorXd Reach(const Eigen::Vector3d& p_W, double yaw = 0.0) {
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      robot::IkOptions options;
      options.seed = seed;
      const robot::IkResult r = ik.Solve(TopDownPose(p_W, yaw), q_start, options);
      if (r.success && checker.Valid(r.q)) return r.q;
    }
    return {};
  }
};

}  // namespace pushtamp::motion
