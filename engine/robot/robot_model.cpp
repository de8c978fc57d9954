#include "engine/robot/robot_model.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::robot {

Eigen::VectorXd RobotModel::FullPositions(const Eigen::VectorXd& q_arm, double finger_m) const {
  if (q_arm.size() != static_cast<int>(arm.size())) {
    throw Error("expected " + std::to_string(arm.size()) + " arm joint positions, got " + std::to_string(q_arm.size()));
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(tree.num_positions());
  for (size_t i = 0; i < arm.size(); ++i) q[arm[i]] = q_arm[static_cast<int>(i)];
  if (finger >= 0) q[finger] = finger_m;
  return q;
}

Eigen::VectorXd RobotModel::ArmPositions(const Eigen::VectorXd& q_full) const {
  Eigen::VectorXd q(static_cast<int>(arm.size()));
  for (size_t i = 0; i < arm.size(); ++i) q[static_cast<int>(i)] = q_full[arm[i]];
  return q;
}

Eigen::Isometry3d RobotModel::ToolPose(const Eigen::VectorXd& q_full) const {
  const std::vector<Eigen::Isometry3d> X_WL = tree.LinkPoses(q_full);
  return X_WL[base].inverse() * X_WL[tool];
}

RobotModel RobotModel::Load(const std::filesystem::path& config_path) {
  const std::string source = config_path.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader r(j, "", source);
  const std::string urdf = r.String("urdf");
  std::filesystem::path urdf_path = std::filesystem::path(urdf).is_absolute() ? std::filesystem::path(urdf)
                                                                             : AssetRoot() / urdf;
  RobotModel m{KinematicTree::FromUrdfFile(urdf_path), r.String("base_link"), r.String("tool_link"), 0, 0, {}, -1};
  auto link = [&](const std::string& field, const std::string& name) {
    try {
      return m.tree.LinkIndex(name);
    } catch (const Error& e) {
      throw FieldError(source, field, e.what());
    }
  };
  m.base = link("base_link", m.base_link);
  m.tool = link("tool_link", m.tool_link);
  m.arm = m.tree.ChainPositions(m.base, m.tool);
  if (r.Has("finger_joint")) {
    try {
      m.finger = m.tree.PositionIndex(r.String("finger_joint"));
    } catch (const Error& e) {
      throw FieldError(source, "finger_joint", e.what());
    }
  }
  return m;
}

RobotModel RobotModel::LoadDefault() { return Load(AssetPath("config/robot.json")); }

}  // namespace pushtamp::robot
