#include "engine/ros/sim_robot.h"

#include <sstream>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/images.h"
#include "engine/render/egl_context.h"
#include "engine/ros/ros_convert.h"
#include "engine/scene/demo_config.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/world.h"
#include "engine/tamp/execution.h"

namespace pushtamp::ros_bridge {

scene::Scene SimScene(const std::string& which, const robot::RobotModel& model) {
  if (which != "demo") return scene::LoadScene(which);
  const scene::DemoConfig c = scene::DefaultDemoConfig();
  scene::Scene s = sim::GenerateScene(c.generator, c.blocks, c.seed, scene::DefaultGeneratorConfig());
  sim::World world(s, &model.tree);
  world.SetRobotPositions(model.FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), s.robot.finger_m));
  world.Settle(c.settle_s);
  world.ReadBack(s);
  return s;
}

SimRobot::SimRobot(const RosConfig& config, const scene::Scene& scene, std::filesystem::path report_path)
    : config_(config), model_(robot::RobotModel::LoadDefault()), scene_(scene), report_path_(std::move(report_path)) {
  finger_m_ = finger_target_m_ = scene_.robot.finger_m;
  q_ = model_.FullPositions(Eigen::Map<const Eigen::VectorXd>(scene_.robot.q_rad.data(), 7), finger_m_);
  q_cmd_prev_ = q_;
  // the hand at its own speed (robot.json): faster, bullet's pads let a lifted cube go
  arm_ = std::make_unique<execute::PhysicalArm>(model_, scene_, execute::DefaultExecuteConfig(), q_);
  // the sim is the robot, not the judge: it reports where the cubes end, and what stopped it
  arm_->set_watch_contacts(false);
  context_ = render::EglContext::Create(render::EglOptions{});
  observer_ = std::make_unique<perception::Observer>(perception::DefaultObservationConfig());
  const std::filesystem::path noise_path = std::filesystem::path(config_.sim.noise).is_absolute()
                                               ? std::filesystem::path(config_.sim.noise)
                                               : AssetPath(config_.sim.noise);
  noise_ = perception::LoadDepthNoiseConfig(noise_path);
  io_ = std::make_unique<RosIo>(config_, RosRole::kSim);
  io_->on_trajectory = [this](const TrajectoryMsg& m) { OnTrajectory(m); };
  io_->on_gripper = [this](const GripperGoal& g) { OnGripper(g); };
  io_->on_fault = [this](const std::string& f) { OnFault(f); };
  // the camera's pose for the bridge's tf lookup
  io_->BroadcastStaticTransform(config_.frames.world, config_.frames.camera, observer_->config().camera.X_WC);
  // rviz and robot_state_publisher: the robot's base at the world's origin, and its urdf
  io_->BroadcastStaticTransform(config_.frames.world, model_.base_link, Eigen::Isometry3d::Identity());
  if (!config_.sim.robot_description.empty()) {
    const std::filesystem::path urdf = DefaultUrdfPath();
    RosIo::SetParam(config_.sim.robot_description, RobotDescription(ReadTextFile(urdf), urdf.parent_path()));
  }
  RosIo::LogInfo("pushtamp-ros-sim: " + std::to_string(scene_.blocks.size()) + " cubes, rendering with " + context_->description());
}

SimRobot::~SimRobot() {
  observer_.reset();
  context_.reset();
}

void SimRobot::OnTrajectory(const TrajectoryMsg& msg) {
  try {
    motion::JointTrajectory t = TimedFromTrajectory(model_, msg, finger_m_);
    if (t.empty()) return;
    active_ = std::move(t);
    active_t_s_ = 0.0;
    ++trajectories_;
    for (auto it = pending_faults_.begin(); it != pending_faults_.end();) {
      if (it->first == trajectories_) {
        const std::string fault = it->second;
        it = pending_faults_.erase(it);
        OnFault(fault);
      } else {
        ++it;
      }
    }
  } catch (const Error& e) {
    RosIo::LogError(std::string("pushtamp-ros-sim: trajectory refused: ") + e.what());
    problems_.push_back(std::string("trajectory refused: ") + e.what());
  }
}

void SimRobot::OnGripper(const GripperGoal& goal) {
  // the hand's motor drives the fingers to a move's width, or closes them on the cube down to a
  // grasp's inner tolerance, at the hand's own speed and with its own force (robot.json; the
  // goal's speed and force are the real hand's): whatever it closes on is held by friction, or not
  finger_target_m_ = std::clamp(0.5 * GripperTargetWidth(goal), 0.0, 0.04);
  arm_->set_finger_goal(finger_target_m_);
}

void SimRobot::FindHeld() {
  // the cube whose centre is near the tool, between closed pads, lifted off its resting height
  const Eigen::Isometry3d X_WT = model_.ToolPose(q_);
  std::optional<std::string> now;
  for (const scene::Box& b : scene_.blocks) {
    const Eigen::Vector3d p = arm_->world().BodyPose(b.name).translation();
    if ((p - X_WT.translation()).norm() < config_.sim.attach_distance_m && finger_m_ < 0.5 * b.size_m.y() + 0.002 &&
        p.z() > b.size_m.z() / 2.0 + 0.003) {
      now = b.name;
    }
  }
  if (now != held_) {
    if (now) RosIo::LogInfo("pushtamp-ros-sim: holding " + *now);
    if (held_) RosIo::LogInfo("pushtamp-ros-sim: released " + *held_);
  }
  held_ = now;
}

void SimRobot::OnFault(const std::string& faults) {
  // "what S [AGE]", several separated by ';', each optionally "at DELAY what ..." (wall seconds
  // from now), so a test can schedule them with one message
  std::istringstream all(faults);
  std::string fault;
  while (std::getline(all, fault, ';')) {
    std::istringstream in(fault);
    std::string what;
    double delay = 0.0, s = 0.0, age = 0.0;
    in >> what;
    // "after_trajectory N ...": when the N-th trajectory arrives (in step with the bridge)
    int n = 0;
    if (what == "after_trajectory" && (in >> n)) {
      std::string rest;
      std::getline(in, rest);
      pending_faults_.emplace_back(n, rest);
      RosIo::LogWarn("pushtamp-ros-sim: fault at trajectory " + std::to_string(n) + ":" + rest);
      continue;
    }
    if (what == "at") in >> delay >> what;
    in >> s;
    const double from = RosIo::WallNow() + std::max(0.0, delay);
    const double until = from + std::max(0.0, s);
    if (what == "drop_depth") {
      drop_depth_from_ = from, drop_depth_until_ = until;
    } else if (what == "drop_camera_info") {
      drop_info_from_ = from, drop_info_until_ = until;
    } else if (what == "pause_joint_states") {
      pause_joints_from_ = from, pause_joints_until_ = until;
    } else if (what == "late_depth" && (in >> age)) {
      late_from_ = from, late_until_ = until;
      late_by_s_ = age;
    } else {
      RosIo::LogWarn("pushtamp-ros-sim: unknown fault '" + fault + "'");
      continue;
    }
    RosIo::LogWarn("pushtamp-ros-sim: fault " + fault);
  }
}

void SimRobot::Step() {
  const double dt = arm_->world().options().time_step_s;
  Eigen::VectorXd q_cmd = q_cmd_prev_;
  if (active_) {
    active_t_s_ += dt;
    q_cmd = active_->At(active_->t_s.front() + active_t_s_);
    if (active_t_s_ >= active_->duration_s()) active_.reset();
  }
  if (arm_->failed()) {
    arm_->StepHolding();
  } else if (!arm_->StepTo(q_cmd, (q_cmd - q_cmd_prev_) / dt, "ros trajectory " + std::to_string(trajectories_))) {
    // the robot stopped (a tracking error: a joint could not follow); it stays where it is
    const execute::FailureEvent& f = arm_->failures().front();
    problems_.push_back(std::string(execute::ToString(f.kind)) + ": " + f.what);
    RosIo::LogError("pushtamp-ros-sim: stopped: " + problems_.back());
  }
  q_cmd_prev_ = q_cmd;
  q_ = arm_->world().robot_positions();
  if (model_.finger >= 0) finger_m_ = q_[model_.finger];
  FindHeld();
}

void SimRobot::PublishJoints() {
  const double now = RosIo::WallNow();
  if (now >= pause_joints_from_ && now < pause_joints_until_) return;
  JointsMsg m;
  m.stamp_s = RosIo::Now();
  m.names = ArmJointNames(model_);
  for (int i : model_.arm) m.positions.push_back(q_[i]);
  if (model_.finger >= 0) {
    m.names.push_back(model_.tree.position_joint(model_.finger).name);
    m.positions.push_back(finger_m_);
  }
  io_->PublishJoints(m);
}

void SimRobot::PublishDepth() {
  const double now = RosIo::WallNow();
  const bool drop_depth = now >= drop_depth_from_ && now < drop_depth_until_;
  const bool drop_info = now >= drop_info_from_ && now < drop_info_until_;
  if (drop_depth && drop_info) return;
  const double stamp = RosIo::Now() - (now >= late_from_ && now < late_until_ ? late_by_s_ : 0.0);
  const render::Camera& camera = observer_->config().camera;
  if (!drop_info) {
    InfoMsg info = InfoFromCamera(camera, config_.frames.camera);
    info.stamp_s = stamp;
    io_->PublishInfo(info);
  }
  if (drop_depth) return;
  scene::Scene now_scene = scene_;
  arm_->ReadBack(now_scene);
  context_->MakeCurrent();
  const cv::Mat clean = perception::DepthImage(observer_->CameraFrame(now_scene, &model_.tree, q_));
  const cv::Mat noisy = perception::AddDepthNoise(clean, noise_, config_.sim.noise_seed * 1000003ULL + depth_frames_++);
  DepthMsg d;
  d.depth = perception::DepthToMillimetres(noisy);
  d.stamp_s = stamp;
  d.frame_id = config_.frames.camera;
  io_->PublishDepth(d);
  // what a realsense driver's point cloud would be (rviz)
  if (io_->PointsWanted()) {
    InfoMsg info = InfoFromCamera(camera, config_.frames.camera);
    io_->PublishPoints(PointsFromDepth(d, info, config_.sim.points_stride));
  }
}

void SimRobot::Report() {
  scene::Scene now_scene = scene_;
  arm_->ReadBack(now_scene);
  const double z_on_plate = scene_.plate.p_WB.z() + scene_.plate.size_m.z() / 2.0;
  int on = 0;
  nlohmann::json cubes = nlohmann::json::array();
  for (const scene::Box& b : now_scene.blocks) {
    const bool on_plate = scene::FootprintOnPlate(b, scene_.plate, 0.002) && std::abs(b.p_WB.z() - z_on_plate - b.size_m.z() / 2.0) < 0.005 &&
                          !(held_ && *held_ == b.name);
    on += on_plate;
    cubes.push_back({{"name", b.name}, {"p_m", {b.p_WB.x(), b.p_WB.y(), b.p_WB.z()}}, {"on_plate", on_plate}});
  }
  const bool all_on_plate = on == static_cast<int>(now_scene.blocks.size());
  // the one success rule, as tamp::ExecutionResult::succeeded: every cube on the plate and no problem
  const nlohmann::json r = {{"blocks", now_scene.blocks.size()},     {"on_plate", on},
                            {"all_on_plate", all_on_plate},
                            {"succeeded", all_on_plate && problems_.empty()}, {"problems", problems_},
                            {"held", held_ ? *held_ : ""},          {"trajectories", trajectories_},
                            {"moving", active_.has_value()},        {"cubes", cubes}};
  const std::string text = r.dump();
  io_->PublishReport(text);
  if (io_->SceneWanted()) io_->PublishSceneMarkers(SceneMarkers(now_scene));
  if (!report_path_.empty() && text != last_report_) WriteTextFileAtomic(report_path_, text + "\n");
  last_report_ = text;
}

void SimRobot::Spin() {
  const double dt = arm_->world().options().time_step_s;
  const double start = RosIo::WallNow();
  double sim_s = 0.0, next_joints = 0.0, next_depth = 0.0, next_report = 0.0;
  while (RosIo::ok()) {
    io_->SpinOnce();
    // simulated time follows the wall clock times the scale, stepped at bullet's rate
    const double wall = RosIo::WallNow() - start;
    int steps = 0;
    while (sim_s < wall * config_.sim.time_scale && steps < 200) {
      Step();
      sim_s += dt;
      ++steps;
    }
    if (wall >= next_joints) {
      PublishJoints();
      next_joints = wall + 1.0 / config_.sim.joint_states_rate_hz;
    }
    if (wall >= next_depth) {
      PublishDepth();
      next_depth = wall + 1.0 / config_.sim.depth_rate_hz;
    }
    if (wall >= next_report) {
      Report();
      next_report = wall + 0.5;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
}

}  // namespace pushtamp::ros_bridge
