#include "engine/ros/ros_config.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::ros_bridge {

namespace {

std::string Topic(const JsonReader& r, const std::string& key) {
  const std::string t = r.String(key);
  if (t.empty() || t[0] != '/') throw FieldError(r.source(), r.Child(key), "expected an absolute topic name (starting with /)");
  return t;
}

int Count(const JsonReader& r, const std::string& key, int lo, int hi) {
  const long long v = r.Integer(key);
  if (v < lo || v > hi) throw FieldError(r.source(), r.Child(key), "expected " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(v);
}

}  // namespace

RosConfig LoadRosConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  JsonReader root(j, "", source);
  RosConfig c;
  JsonReader f = root.Object("frames");
  c.frames.world = f.String("world");
  c.frames.camera = f.String("camera");
  c.frames.camera_pose_from_tf = f.Bool("camera_pose_from_tf");
  JsonReader t = root.Object("topics");
  c.topics.depth = Topic(t, "depth");
  c.topics.camera_info = Topic(t, "camera_info");
  c.topics.joint_states = Topic(t, "joint_states");
  c.topics.trajectory = Topic(t, "trajectory");
  c.topics.gripper_move = Topic(t, "gripper_move");
  c.topics.gripper_grasp = Topic(t, "gripper_grasp");
  c.topics.request = Topic(t, "request");
  c.topics.status = Topic(t, "status");
  c.topics.markers = Topic(t, "markers");
  c.topics.points = Topic(t, "points");
  c.topics.sim_scene = Topic(t, "sim_scene");
  c.topics.sim_report = Topic(t, "sim_report");
  c.topics.sim_fault = Topic(t, "sim_fault");
  JsonReader b = root.Object("bridge");
  BridgeConfig& br = c.bridge;
  br.max_depth_age_s = b.Positive("max_depth_age_s");
  br.max_camera_info_age_s = b.Positive("max_camera_info_age_s");
  br.max_joint_states_age_s = b.Positive("max_joint_states_age_s");
  br.settle_after_motion_s = b.NonNegative("settle_after_motion_s");
  br.wait_for_data_s = b.Positive("wait_for_data_s");
  br.retries = Count(b, "retries", 0, 1000);
  br.goal_tolerance_rad = b.Positive("goal_tolerance_rad");
  br.start_tolerance_rad = b.Positive("start_tolerance_rad");
  br.motion_timeout_factor = b.Positive("motion_timeout_factor");
  br.motion_timeout_extra_s = b.NonNegative("motion_timeout_extra_s");
  br.grasp_epsilon_inner_m = b.NonNegative("grasp_epsilon_inner_m");
  br.grasp_epsilon_outer_m = b.NonNegative("grasp_epsilon_outer_m");
  br.grasp_force_n = b.Positive("grasp_force_n");
  br.gripper_speed_mps = b.Positive("gripper_speed_mps");
  br.gripper_wait_s = b.NonNegative("gripper_wait_s");
  br.pusher = b.String("pusher");
  if (br.pusher != "learned" && br.pusher != "random" && br.pusher != "heuristic" && br.pusher != "none") {
    throw FieldError(source, b.Child("pusher"), "expected learned, random, heuristic or none");
  }
  const long long seed = b.Integer("seed");
  if (seed < 0) throw FieldError(source, b.Child("seed"), "must be >= 0");
  br.seed = static_cast<unsigned long long>(seed);
  br.max_pushes = Count(b, "max_pushes", 0, 1000);
  br.budget_s = b.Positive("budget_s");
  JsonReader s = root.Object("sim");
  c.sim.scene = s.String("scene");
  c.sim.depth_rate_hz = s.Positive("depth_rate_hz");
  c.sim.joint_states_rate_hz = s.Positive("joint_states_rate_hz");
  c.sim.time_scale = s.Positive("time_scale");
  c.sim.noise = s.String("noise");
  const long long noise_seed = s.Integer("noise_seed");
  if (noise_seed < 0) throw FieldError(source, s.Child("noise_seed"), "must be >= 0");
  c.sim.noise_seed = static_cast<unsigned long long>(noise_seed);
  c.sim.attach_distance_m = s.Positive("attach_distance_m");
  c.sim.robot_description = s.String("robot_description");
  if (!c.sim.robot_description.empty() && c.sim.robot_description[0] != '/') {
    throw FieldError(source, s.Child("robot_description"), "expected an absolute parameter name (starting with /) or empty");
  }
  c.sim.points_stride = Count(s, "points_stride", 1, 64);
  return c;
}

RosConfig DefaultRosConfig() { return LoadRosConfig(AssetPath("config/ros.json")); }

}  // namespace pushtamp::ros_bridge
