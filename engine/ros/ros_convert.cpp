#include "engine/ros/ros_convert.h"

#include "engine/execute/execute_config.h"
#include "engine/execute/joint_profile.h"

#include <algorithm>
#include <cmath>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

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
    m.q_W = Eigen::Quaterniond(Eigen::AngleAxisd(cubes[i].yaw_rad, Eigen::Vector3d::UnitZ()));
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

MarkerMsg ProposedPushArrow(const push::PushGrid& grid, const push::PushAction& action, double height_m, bool valid, int id) {
  MarkerMsg m;
  m.kind = MarkerMsg::Kind::kArrow;
  m.ns = "proposed";
  m.id = id;
  const Eigen::Vector2d a = grid.CellCentre(action.sx, action.sy), b = grid.CellCentre(action.ex, action.ey);
  m.points_W = {Eigen::Vector3d(a.x(), a.y(), height_m), Eigen::Vector3d(b.x(), b.y(), height_m)};
  m.scale = Eigen::Vector3d(0.004, 0.009, 0.012);
  m.r = valid ? 0.1f : 0.9f, m.g = valid ? 0.8f : 0.1f, m.b = 0.1f, m.a = 0.8f;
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

std::vector<MarkerMsg> SceneMarkers(const scene::Scene& scene) {
  std::vector<MarkerMsg> out;
  auto box = [&](const scene::Box& b, const std::string& ns, int id, float r, float g, float bl, float a) {
    MarkerMsg m;
    m.kind = MarkerMsg::Kind::kCube;
    m.ns = ns;
    m.id = id;
    m.p_W = b.p_WB;
    m.q_W = b.q_WB;
    m.scale = b.size_m;
    m.r = r, m.g = g, m.b = bl, m.a = a;
    out.push_back(m);
  };
  for (size_t i = 0; i < scene.walls.size(); ++i) box(scene.walls[i], "walls", static_cast<int>(i), 0.55f, 0.45f, 0.35f, 0.6f);
  box(scene.plate, "plate", 0, 0.85f, 0.85f, 0.9f, 0.8f);
  for (size_t i = 0; i < scene.blocks.size(); ++i) box(scene.blocks[i], "true_cubes", static_cast<int>(i), 1.0f, 0.55f, 0.1f, 0.35f);
  return out;
}

void MarkerBoard::Apply(const std::vector<MarkerMsg>& markers) {
  for (const MarkerMsg& m : markers) {
    if (m.kind == MarkerMsg::Kind::kDeleteAll) {
      std::erase_if(markers_, [&](const auto& kv) { return kv.first.first == m.ns; });
    } else {
      markers_[{m.ns, m.id}] = m;
    }
  }
}

std::vector<MarkerMsg> MarkerBoard::All() const {
  MarkerMsg clear;
  clear.kind = MarkerMsg::Kind::kDeleteAll;
  std::vector<MarkerMsg> out = {clear};
  for (const auto& kv : markers_) out.push_back(kv.second);
  return out;
}

std::string RobotDescription(const std::string& urdf_text, const std::filesystem::path& urdf_dir) {
  // <mesh filename="..."/>: urdf's only file reference
  std::string out;
  size_t at = 0;
  const std::string key = "filename=\"";
  for (size_t k = urdf_text.find(key); k != std::string::npos; k = urdf_text.find(key, at)) {
    const size_t begin = k + key.size(), end = urdf_text.find('"', begin);
    if (end == std::string::npos) break;
    const std::string name = urdf_text.substr(begin, end - begin);
    out += urdf_text.substr(at, begin - at);
    const bool uri = name.find("://") != std::string::npos;
    out += uri ? name : "file://" + (std::filesystem::path(name).is_absolute() ? name : (urdf_dir / name).lexically_normal().string());
    at = end;
  }
  return out + urdf_text.substr(at);
}

std::filesystem::path DefaultUrdfPath() {
  const std::string source = AssetPath("config/robot.json").string();
  const nlohmann::json j = ParseJsonFile(source);
  const std::string urdf = JsonReader(j, "", source).String("urdf");
  return std::filesystem::path(urdf).is_absolute() ? std::filesystem::path(urdf) : AssetPath(urdf);
}

PointsMsg PointsFromDepth(const DepthMsg& depth, const InfoMsg& info, int stride) {
  if (!(info.fx > 0.0 && info.fy > 0.0)) throw Error("camera_info: K has no focal length");
  if (depth.depth.type() != CV_16U && depth.depth.type() != CV_32F) throw Error("depth image: expected CV_16U or CV_32F");
  if (stride < 1) throw Error("point cloud: stride must be >= 1");
  PointsMsg p;
  p.stamp_s = depth.stamp_s;
  p.frame_id = depth.frame_id;
  const bool mm = depth.depth.type() == CV_16U;
  for (int v = 0; v < depth.depth.rows; v += stride) {
    for (int u = 0; u < depth.depth.cols; u += stride) {
      const double z = mm ? 0.001 * depth.depth.at<std::uint16_t>(v, u) : depth.depth.at<float>(v, u);
      if (!(z > 0.0) || !std::isfinite(z)) continue;
      p.xyz.push_back(static_cast<float>((u - info.cx) * z / info.fx));
      p.xyz.push_back(static_cast<float>((v - info.cy) * z / info.fy));
      p.xyz.push_back(static_cast<float>(z));
    }
  }
  return p;
}

}  // namespace pushtamp::ros_bridge
