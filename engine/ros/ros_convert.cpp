#include "engine/ros/ros_convert.h"

#include "engine/execute/execute_config.h"
#include "engine/execute/joint_profile.h"

#include <algorithm>

#include "engine/common/error.h"

namespace pushtamp::ros_bridge {

render::Camera CameraFromInfo(const InfoMsg& info, const Eigen::Isometry3d& X_WC, double near_m, double far_m) {
  if (!(info.fx > 0.0 && info.fy > 0.0)) {
    throw Error("camera_info: K has no focal length (fx " + std::to_string(info.fx) + ", fy " + std::to_string(info.fy) + ")");
  }
  if (info.width <= 0 || info.height <= 0) throw Error("camera_info: no image size");
  render::Camera c;
  c.projection = render::Camera::Projection::kPerspective;
  c.width_px = info.width;
  c.height_px = info.height;
  c.fx = info.fx;
  c.fy = info.fy;
  c.cx = info.cx;
  c.cy = info.cy;
  c.near_m = near_m;
  c.far_m = far_m;
  c.X_WC = X_WC;
  return c;
}

InfoMsg InfoFromCamera(const render::Camera& camera, const std::string& frame_id) {
  InfoMsg i;
  i.width = camera.width_px;
  i.height = camera.height_px;
  i.fx = camera.fx;
  i.fy = camera.fy;
  i.cx = camera.cx;
  i.cy = camera.cy;
  i.frame_id = frame_id;
  return i;
}

std::vector<std::string> ArmJointNames(const robot::RobotModel& model) {
  std::vector<std::string> names;
  for (int i : model.arm) names.push_back(model.tree.position_joint(i).name);
  return names;
}

bool ArmFromJoints(const robot::RobotModel& model, const JointsMsg& joints, Eigen::VectorXd* q_arm) {
  q_arm->resize(static_cast<int>(model.arm.size()));
  for (size_t i = 0; i < model.arm.size(); ++i) {
    const std::string& name = model.tree.position_joint(model.arm[i]).name;
    const auto it = std::find(joints.names.begin(), joints.names.end(), name);
    if (it == joints.names.end()) return false;
    const size_t k = static_cast<size_t>(it - joints.names.begin());
    if (k >= joints.positions.size()) return false;
    (*q_arm)[static_cast<int>(i)] = joints.positions[k];
  }
  return true;
}

TrajectoryMsg TrajectoryFromTimed(const robot::RobotModel& model, const motion::JointTrajectory& trajectory) {
  TrajectoryMsg m;
  m.names = ArmJointNames(model);
  const double t0 = trajectory.t_s.empty() ? 0.0 : trajectory.t_s.front();
  for (size_t k = 0; k < trajectory.q.size(); ++k) {
    std::vector<double> p;
    for (int i : model.arm) p.push_back(trajectory.q[k][i]);
    m.positions.push_back(std::move(p));
    m.t_s.push_back(trajectory.t_s[k] - t0);
  }
  return m;
}

TrajectoryMsg TrajectoryFromPath(const robot::RobotModel& model, const std::vector<Eigen::VectorXd>& path, double velocity_scale) {
  if (path.empty()) return TrajectoryMsg{ArmJointNames(model), {}, {}};
  // timed within the panda's velocity and acceleration limits (robot.json, engine/execute), so a
  // controller can follow it; 25 points a second of the 240 Hz profile
  const execute::ExecuteConfig& limits = execute::DefaultExecuteConfig();
  const Eigen::VectorXd v_max = limits.max_velocity_radps * velocity_scale;
  const Eigen::VectorXd a_max = limits.max_acceleration_radps2 * limits.acceleration_scale;
  constexpr double kDt_s = 1.0 / 240.0;
  constexpr int kEvery = 10;
  const execute::JointSamples samples = execute::ProfilePath(
      path, model.arm, v_max, a_max, kDt_s, execute::CornerBlend{limits.corner_blend_s, limits.corner_deviation_rad});
  motion::JointTrajectory t;
  t.t_s.push_back(0.0);
  t.q.push_back(path.front());
  for (size_t k = 0; k < samples.q.size(); ++k) {
    if ((k + 1) % kEvery != 0 && k + 1 != samples.q.size()) continue;
    t.t_s.push_back(static_cast<double>(k + 1) * kDt_s);
    t.q.push_back(samples.q[k]);
  }
  return TrajectoryFromTimed(model, t);
}

motion::JointTrajectory TimedFromTrajectory(const robot::RobotModel& model, const TrajectoryMsg& msg, double finger_m) {
  std::vector<size_t> column;
  for (int i : model.arm) {
    const std::string& name = model.tree.position_joint(i).name;
    const auto it = std::find(msg.names.begin(), msg.names.end(), name);
    if (it == msg.names.end()) throw Error("joint trajectory: joint '" + name + "' is missing");
    column.push_back(static_cast<size_t>(it - msg.names.begin()));
  }
  if (msg.t_s.size() != msg.positions.size()) throw Error("joint trajectory: times and points differ in number");
  motion::JointTrajectory t;
  double last = -1.0;
  for (size_t k = 0; k < msg.positions.size(); ++k) {
    if (msg.positions[k].size() != msg.names.size()) {
      throw Error("joint trajectory: point " + std::to_string(k) + " has " + std::to_string(msg.positions[k].size()) +
                  " positions for " + std::to_string(msg.names.size()) + " joints");
    }
    if (!(msg.t_s[k] >= last)) throw Error("joint trajectory: point " + std::to_string(k) + " goes back in time");
    last = msg.t_s[k];
    Eigen::VectorXd q_arm(static_cast<int>(column.size()));
    for (size_t i = 0; i < column.size(); ++i) q_arm[static_cast<int>(i)] = msg.positions[k][column[i]];
    t.t_s.push_back(msg.t_s[k]);
    t.q.push_back(model.FullPositions(q_arm, finger_m));
  }
  return t;
}

std::vector<MarkerMsg> CubeMarkers(const std::vector<perception::CubePose>& cubes, double edge_m) {
  std::vector<MarkerMsg> out;
  MarkerMsg clear;
  clear.kind = MarkerMsg::Kind::kDeleteAll;
  clear.ns = "cubes";
  out.push_back(clear);
  for (size_t i = 0; i < cubes.size(); ++i) {
    MarkerMsg m;
    m.kind = MarkerMsg::Kind::kCube;
    m.ns = "cubes";
    m.id = static_cast<int>(i);
    m.p_W = Eigen::Vector3d(cubes[i].p_WB_xy_m.x(), cubes[i].p_WB_xy_m.y(), 0.5 * edge_m);
    m.yaw_rad = cubes[i].yaw_rad;
    m.scale = Eigen::Vector3d::Constant(edge_m);
    m.r = 0.2f, m.g = 0.6f, m.b = 1.0f, m.a = 0.7f;
    out.push_back(m);
  }
  return out;
}

MarkerMsg PushArrow(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, int id) {
  MarkerMsg m;
  m.kind = MarkerMsg::Kind::kArrow;
  m.ns = "push";
  m.id = id;
  m.points_W = {from_W, to_W};
  m.scale = Eigen::Vector3d(0.008, 0.016, 0.02);
  m.r = 1.0f, m.g = 0.4f, m.b = 0.0f, m.a = 1.0f;
  return m;
}

MarkerMsg ToolPath(const robot::RobotModel& model, const std::vector<Eigen::VectorXd>& path, int id) {
  MarkerMsg m;
  m.kind = MarkerMsg::Kind::kLineStrip;
  m.ns = "plan";
  m.id = id;
  m.scale = Eigen::Vector3d(0.004, 0.004, 0.004);
  m.r = 0.0f, m.g = 0.8f, m.b = 0.3f, m.a = 1.0f;
  for (const Eigen::VectorXd& q : path) m.points_W.push_back(model.ToolPose(q).translation());
  return m;
}

}  // namespace pushtamp::ros_bridge
