#include "engine/ros/bridge.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

#include "engine/common/error.h"
#include "engine/motion/motion_planner.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/ros/ros_convert.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/world.h"

namespace pushtamp::ros_bridge {

namespace {

double MaxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

std::string Num(double x) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << x;
  return s.str();
}

}  // namespace

Bridge::Bridge(const RosConfig& config, const scene::Scene& like_scene)
    : config_(config),
      like_scene_(like_scene),
      world_(hybrid::HybridWorld::Default()),
      observation_config_(perception::DefaultObservationConfig()),
      depth_options_(perception::DepthObservationOptionsOf(observation_config_)),
      estimator_(perception::DefaultCubeEstimatorConfig()) {
  const scene::GeneratorConfig g = scene::DefaultGeneratorConfig();
  block_ = like_scene.blocks.empty() ? scene::Box{} : like_scene.blocks.front();
  if (like_scene.blocks.empty()) {
    block_.mass_kg = g.block_mass_kg;
    block_.friction = g.block_friction;
  }
  if (config_.bridge.pusher != "none") {
    pusher::PusherOptions options;
    options.kind = config_.bridge.pusher;
    pusher_ = pusher::MakePusher(options, pusher::PusherGeometry::Default());
  }
  io_ = std::make_unique<RosIo>(config_, RosRole::kBridge);
  io_->on_depth = [this](const DepthMsg& m) { depth_ = m; };
  io_->on_info = [this](const InfoMsg& m) {
    info_ = m;
    info_received_s_ = RosIo::Now();
  };
  io_->on_joints = [this](const JointsMsg& m) {
    joints_ = m;
    joints_received_s_ = RosIo::Now();
  };
  io_->on_request = [this] { requested_ = true; };
}

Bridge::~Bridge() = default;

void Bridge::Status(const std::string& text) {
  RosIo::LogInfo("pushtamp: " + text);
  io_->PublishStatus(text);
}

void Bridge::Fail(const std::string& text) {
  RosIo::LogError("pushtamp: failed: " + text);
  io_->PublishStatus("failed: " + text);
}

bool Bridge::WaitUntil(double s, const std::function<bool()>& done) {
  const double end = RosIo::WallNow() + s;
  while (RosIo::ok()) {
    io_->SpinOnce();
    if (done()) return true;
    if (RosIo::WallNow() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

void Bridge::Spin() {
  Status("ready: publish std_msgs/Empty on " + config_.topics.request);
  while (RosIo::ok()) {
    io_->SpinOnce();
    if (requested_) {
      requested_ = false;
      try {
        RunRequest();
      } catch (const std::exception& e) {
        // bad data or a planner error ends this request, never the node
        Fail(std::string("request ended by an error: ") + e.what());
      }
      Status("ready");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::optional<Eigen::VectorXd> Bridge::ArmNow() const {
  Eigen::VectorXd q;
  if (!joints_ || !ArmFromJoints(*world_.model, *joints_, &q)) return std::nullopt;
  return q;
}

double Bridge::JointsAge() const {
  if (!joints_) return 1e9;
  // by the stamp where there is one (a queue that waited during a solve is old), else by arrival
  return RosIo::Now() - (joints_->stamp_s > 0.0 ? joints_->stamp_s : joints_received_s_);
}

bool Bridge::FreshJoints(const std::string& what) {
  const double limit = config_.bridge.max_joint_states_age_s;
  auto fresh = [&] { return JointsAge() <= limit && ArmNow(); };
  if (fresh()) return true;
  for (int attempt = 1; attempt <= config_.bridge.retries + 1; ++attempt) {
    const std::string last = joints_ ? "last message " + Num(JointsAge()) + " s old" : "none received";
    RosIo::LogWarn("pushtamp: joint_states gap before " + what + ": " + last + " on " + config_.topics.joint_states +
                   " (limit " + Num(limit) + " s); nothing sent, retry " + std::to_string(attempt) + "/" +
                   std::to_string(config_.bridge.retries + 1));
    if (WaitUntil(config_.bridge.wait_for_data_s, fresh)) return true;
  }
  return false;
}

std::optional<Bridge::Seen> Bridge::Observe(double not_before_s) {
  const BridgeConfig& b = config_.bridge;
  std::string why;
  // what makes the latest depth image usable now; `why` says what is missing
  auto usable = [&]() -> bool {
    const double now = RosIo::Now();
    if (!info_ || now - info_received_s_ > b.max_camera_info_age_s) {
      why = "camera_info missing: " + (info_ ? "last one " + Num(now - info_received_s_) + " s ago" : std::string("none received")) +
            " on " + config_.topics.camera_info + " (limit " + Num(b.max_camera_info_age_s) + " s)";
      return false;
    }
    if (!depth_) {
      why = "no depth image received on " + config_.topics.depth;
      return false;
    }
    if (depth_->stamp_s < not_before_s) {
      why = "depth image stamped " + Num(not_before_s - depth_->stamp_s) +
            " s before the scene could be seen still (request, or end of the last motion + settle): waiting for a newer one (dropped or late depth)";
      return false;
    }
    const double age = now - depth_->stamp_s;
    if (age > b.max_depth_age_s) {
      why = "late depth image: stamped " + Num(age) + " s ago (limit " + Num(b.max_depth_age_s) + " s)";
      return false;
    }
    if (depth_->depth.cols != info_->width || depth_->depth.rows != info_->height) {
      why = "depth image " + std::to_string(depth_->depth.cols) + " x " + std::to_string(depth_->depth.rows) + " but camera_info " +
            std::to_string(info_->width) + " x " + std::to_string(info_->height);
      return false;
    }
    return true;
  };
  for (int attempt = 1; attempt <= b.retries + 1; ++attempt) {
    if (WaitUntil(b.wait_for_data_s, usable)) {
      const DepthMsg depth = *depth_;
      const InfoMsg info = *info_;
      Eigen::Isometry3d X_WC = observation_config_.camera.X_WC;
      if (config_.frames.camera_pose_from_tf) {
        const std::string frame = depth.frame_id.empty() ? config_.frames.camera : depth.frame_id;
        std::string error;
        if (!io_->LookupTransform(config_.frames.world, frame, &X_WC, &error)) {
          why = "no camera pose (" + config_.frames.world + " <- " + frame + "): " + error;
          RosIo::LogWarn("pushtamp: " + why + "; retry " + std::to_string(attempt) + "/" + std::to_string(b.retries + 1));
          WaitUntil(b.wait_for_data_s, [] { return false; });
          continue;
        }
      }
      const render::Camera camera = CameraFromInfo(info, X_WC, observation_config_.camera.near_m, observation_config_.camera.far_m);
      Seen seen;
      seen.depth_stamp_s = depth.stamp_s;
      seen.estimate = perception::EstimateScene(depth.depth, camera, like_scene_, block_, depth_options_, estimator_);
      seen.scene = seen.estimate.scene;
      RosIo::LogInfo("pushtamp: " + std::to_string(seen.scene.blocks.size()) + " cube(s) estimated from depth stamped " +
                     Num(seen.depth_stamp_s) + " in " + Num(1000.0 * (seen.estimate.observe_s + seen.estimate.estimate_s)) + " ms");
      Markers(CubeMarkers(seen.estimate.cubes.cubes, estimator_.edge_m));
      return seen;
    }
    RosIo::LogWarn("pushtamp: " + why + "; retry " + std::to_string(attempt) + "/" + std::to_string(b.retries + 1));
  }
  Fail("no usable depth after " + std::to_string(b.retries + 1) + " tries: " + why);
  return std::nullopt;
}

bool Bridge::Move(const TrajectoryMsg& trajectory, const std::string& what) {
  if (trajectory.positions.empty()) return true;
  const BridgeConfig& b = config_.bridge;
  if (!FreshJoints(what)) {
    Fail("joint_states stale before " + what + ": no trajectory sent");
    return false;
  }
  const Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(trajectory.positions.front().data(),
                                                                  static_cast<int>(trajectory.positions.front().size()));
  const Eigen::VectorXd goal = Eigen::Map<const Eigen::VectorXd>(trajectory.positions.back().data(),
                                                                 static_cast<int>(trajectory.positions.back().size()));
  const double off = MaxAbs(*ArmNow() - start);
  if (off > b.start_tolerance_rad) {
    Fail(what + ": the arm is " + Num(off) + " rad from the trajectory's start (tolerance " + Num(b.start_tolerance_rad) +
         "): not sent");
    return false;
  }
  io_->PublishTrajectory(trajectory);
  ++trajectories_sent_;
  const double sent = RosIo::Now();
  const double duration = trajectory.t_s.back();
  RosIo::LogInfo("pushtamp: sent " + what + " (" + std::to_string(trajectory.positions.size()) + " points, " + Num(duration) + " s)");
  if (latency_pending_) {
    latency_pending_ = false;
    RosIo::LogInfo("pushtamp: latency from the depth message to the first trajectory: " +
                   Num(1000.0 * (sent - request_depth_stamp_s_)) + " ms");
  }
  // done when fresh joint states put the arm at the goal; a gap is logged and waited out
  bool in_gap = false;
  auto done = [&] {
    const double age = JointsAge();
    if (age > b.max_joint_states_age_s) {
      if (!in_gap) {
        RosIo::LogWarn("pushtamp: joint_states gap during " + what + ": last message " + Num(age) + " s ago (limit " +
                       Num(b.max_joint_states_age_s) + " s); nothing more is sent until they are back");
      }
      in_gap = true;
      return false;
    }
    if (in_gap) RosIo::LogInfo("pushtamp: joint_states back during " + what);
    in_gap = false;
    const std::optional<Eigen::VectorXd> q = ArmNow();
    return q && RosIo::Now() - sent >= 0.5 * duration && MaxAbs(*q - goal) <= b.goal_tolerance_rad;
  };
  if (!WaitUntil(b.motion_timeout_factor * duration + b.motion_timeout_extra_s, done)) {
    Fail(what + ": the arm did not reach the trajectory's end in time");
    return false;
  }
  motion_end_s_ = RosIo::Now();
  return true;
}

GripperGoal Bridge::MoveGoal(double width_m) const {
  GripperGoal g;
  g.kind = GripperGoal::Kind::kMove;
  g.width_m = width_m;
  g.speed_mps = config_.bridge.gripper_speed_mps;
  return g;
}

GripperGoal Bridge::GraspGoal() const {
  GripperGoal g;
  g.kind = GripperGoal::Kind::kGrasp;
  g.width_m = estimator_.edge_m;  // the cube, face to face
  g.speed_mps = config_.bridge.gripper_speed_mps;
  g.epsilon_inner_m = config_.bridge.grasp_epsilon_inner_m;
  g.epsilon_outer_m = config_.bridge.grasp_epsilon_outer_m;
  g.force_n = config_.bridge.grasp_force_n;
  return g;
}

bool Bridge::Gripper(const GripperGoal& goal, const std::string& what) {
  io_->PublishGripper(goal);
  RosIo::LogInfo("pushtamp: gripper " + std::string(goal.kind == GripperGoal::Kind::kGrasp ? "grasp" : "move") + " " + what +
                 " (width " + Num(goal.width_m) + " m)");
  WaitUntil(config_.bridge.gripper_wait_s, [] { return false; });
  return true;
}

void Bridge::Markers(const std::vector<MarkerMsg>& markers) {
  board_.Apply(markers);
  io_->PublishMarkers(board_.All());
}

bool Bridge::ExecutePush(const push::PushResult& push) {
  const robot::RobotModel& model = *world_.model;
  const double scale = world_.oracle->motion().velocity_scale;
  Markers({PushArrow(push.p_start_W, push.p_end_W, trajectories_sent_)});
  // the fingers as the push was planned and simulated with
  if (model.finger >= 0 && !push.trajectory.q.empty()) Gripper(MoveGoal(2.0 * push.trajectory.q.front()[model.finger]), "set for the push");
  if (!Move(TrajectoryFromPath(model, push.transit, scale), "push transit")) return false;
  if (!Move(TrajectoryFromTimed(model, push.trajectory), "push")) return false;
  // home again, out of the camera's view: planned on the scene the push is predicted to leave
  sim::World world(push.scene_after, &model.tree);
  const Eigen::VectorXd home = world_.oracle->Home(push.scene_after);
  const Eigen::VectorXd from = push.trajectory.q.back();
  world.SetRobotPositions(from);
  motion::RobotCollisionChecker checker(model, world, world_.oracle->motion(), home);
  motion::MotionPlanner planner(checker, world_.oracle->motion());
  const motion::PlanResult back = planner.Plan(from, home);
  if (!back.solved) {
    Fail("no motion home after the push: " + back.status);
    return false;
  }
  return Move(TrajectoryFromPath(model, back.path, scale), "push return home");
}

bool Bridge::ExecutePlan(const tamp::SolveResult& plan) {
  const robot::RobotModel& model = *world_.model;
  const double scale = world_.oracle->motion().velocity_scale;
  std::vector<MarkerMsg> paths;
  int id = 0;
  for (const tamp::PlanStep& s : plan.steps) paths.push_back(ToolPath(model, s.approach, id++));
  Markers(paths);
  auto reversed = [](std::vector<Eigen::VectorXd> p) {
    std::reverse(p.begin(), p.end());
    return p;
  };
  for (const tamp::PlanStep& s : plan.steps) {
    const std::string tag = s.action + " " + s.block;
    // open as planned before going down to a cube
    if (s.action == "pick") Gripper(MoveGoal(2.0 * s.finger_m), "open for " + s.block);
    if (!Move(TrajectoryFromPath(model, s.to, scale), tag + " to")) return false;
    if (!Move(TrajectoryFromPath(model, s.approach, scale), tag + " approach")) return false;
    if (s.action == "pick") {
      Gripper(GraspGoal(), "close on " + s.block);
    } else {
      Gripper(MoveGoal(2.0 * s.finger_m), "open at the plate");
    }
    if (!Move(TrajectoryFromPath(model, tamp::LiftPath(s), scale), tag + (s.action == "pick" ? " lift" : " retreat"))) return false;
    if (!Move(TrajectoryFromPath(model, reversed(s.back), scale), tag + " back")) return false;
  }
  return true;
}

bool Bridge::RunRequest() {
  Status("request: observing");
  trajectories_sent_ = 0;
  // the last request's pushes and plan leave the picture
  std::vector<MarkerMsg> clear(3);
  for (MarkerMsg& m : clear) m.kind = MarkerMsg::Kind::kDeleteAll;
  clear[0].ns = "push", clear[1].ns = "proposed", clear[2].ns = "plan";
  Markers(clear);
  std::optional<Seen> seen = Observe(RosIo::Now());
  if (!seen) return false;
  request_depth_stamp_s_ = seen->depth_stamp_s;
  latency_pending_ = true;
  hybrid::HybridConfig hc;
  hc.max_pushes = config_.bridge.max_pushes;
  hc.budget_s = config_.bridge.budget_s;
  hc.execute = false;  // the plan runs on the robot
  hybrid::HybridPlanner planner(*world_.oracle, pusher_.get(), hc, config_.bridge.seed);
  planner.initialize(seen->scene);
  size_t pushes_seen = 0;
  while (RosIo::ok()) {
    io_->SpinOnce();
    const StepStatus st = planner.step();
    // a push the planner found valid in its simulation of the estimated scene: on the robot,
    // then home and observe again
    if (planner.pushes().size() > pushes_seen) {
      // every push the planner simulated, valid or not
      const push::PushConfig& pc = world_.oracle->push_config();
      std::vector<MarkerMsg> proposed;
      for (size_t k = pushes_seen; k < planner.pushes().size(); ++k) {
        const pusher::EpisodePush& p = planner.pushes()[k];
        proposed.push_back(ProposedPushArrow(pc.grid, p.action, pc.push_height_m, p.valid, static_cast<int>(k)));
      }
      Markers(proposed);
      pushes_seen = planner.pushes().size();
      if (planner.pushes().back().valid && planner.last_push()) {
        Status("push " + std::to_string(pushes_seen) + " on the robot");
        if (!ExecutePush(*planner.last_push())) return false;
        seen = Observe(motion_end_s_ + config_.bridge.settle_after_motion_s);
        if (!seen) return false;
        planner.Reobserve(seen->scene);
      }
    }
    if (st == StepStatus::IN_PROGRESS) continue;
    if (st != StepStatus::SOLVED) {
      Fail("the planner ended " + std::string(ToString(st)) + ": " + planner.outcome());
      return false;
    }
    break;
  }
  if (!RosIo::ok()) return false;
  Status("plan found: " + std::to_string(planner.last_solve().steps.size()) + " steps after " + std::to_string(pushes_seen) +
         " push(es); executing");
  if (!ExecutePlan(planner.last_solve())) return false;
  Status("done: plan executed (" + std::to_string(trajectories_sent_) + " trajectories)");
  return true;
}

}  // namespace pushtamp::ros_bridge
