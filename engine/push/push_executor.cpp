#include "engine/push/push_executor.h"

#include "engine/execute/physical_arm.h"

#include <atomic>
#include <chrono>
#include <cmath>

#include "engine/common/rotation.h"
#include "engine/motion/cartesian_path.h"
#include "engine/motion/motion_planner.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/perception/images.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/sim/world.h"

namespace pushtamp::push {

namespace {

using Clock = std::chrono::steady_clock;
std::atomic<long long> wall_capped_transits{0};
double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string Names(const std::vector<sim::Contact>& contacts) {
  std::string out;
  for (size_t i = 0; i < contacts.size() && i < 3; ++i) {
    out += (i ? ", " : "") + contacts[i].body_a + " / " + contacts[i].body_b;
  }
  return out.empty() ? "?" : out;
}

}  // namespace

long long WallCappedTransits() { return wall_capped_transits.load(); }

bool PushExecutor::RestOfRetreatIsClear(sim::World& world, const motion::JointTrajectory& trajectory,
                                        double t_now_s) const {
  const double remaining_s = trajectory.t_s.back() - t_now_s;
  // nothing may close the clearance while the robot would still be on its way
  if (world.FastestBodySpeed() * remaining_s >= config_.retreat_clearance_m) return false;
  const sim::CollisionFilter clear = world.MakeCollisionFilter({}, {}, {}, config_.retreat_clearance_m);
  const Eigen::VectorXd q_now = trajectory.At(t_now_s);
  bool touches = false;
  for (size_t i = 0; i < trajectory.q.size() && !touches; ++i) {
    if (trajectory.t_s[i] > t_now_s) {
      world.SetRobotPositions(trajectory.q[i]);
      touches = world.RobotInCollision(clear);
    }
  }
  // put the robot back where it is: the next step derives its velocity from here as before
  world.SetRobotPositions(q_now);
  return !touches;
}

PushExecutor::PushExecutor(const robot::RobotModel& model, perception::Observer& observer, const PushConfig& config,
                           const motion::MotionConfig& motion)
    : model_(model), observer_(observer), config_(config), motion_(motion) {}

PushPlan PushExecutor::PlanPushAtYaw(const Eigen::Vector3d& p_start_W, const Eigen::Vector3d& p_end_W, double yaw,
                                     const Eigen::VectorXd& q_start, motion::RobotCollisionChecker& checker,
                                     motion::MotionPlanner& planner, const robot::InverseKinematics& ik,
                                     const sim::CollisionFilter& pushing) const {
  PushPlan plan;
  const Eigen::Vector3d up_m(0, 0, config_.safe_height_m - config_.push_height_m);
  robot::IkOptions options;
  options.seed = motion_.seed;
  options.max_attempts = config_.ik_attempts;
  const robot::IkResult above = ik.Solve(TopDownPose(p_start_W + up_m, yaw), q_start, options);
  if (!above.success) {
    plan.failure = "no ik solution above the start cell";
    return plan;
  }
  if (!checker.Valid(above.q)) {
    plan.failure = "the pose above the start cell collides (" + Names(checker.Contacts(above.q)) + ")";
    return plan;
  }
  const motion::PlanResult transit = planner.Plan(q_start, above.q);
  plan.transit_wall_capped = transit.hit_time_limit;
  if (!transit.solved) {
    plan.failure = "transit: " + transit.status;
    return plan;
  }
  // down must touch nothing; along the line and up the hand and fingers may touch blocks and walls
  auto line_to = [&](const Eigen::VectorXd& from, const Eigen::Vector3d& p_W, const sim::CollisionFilter* filter) {
    return motion::PlanCartesianLine(model_, ik, from, TopDownPose(p_W, yaw), motion_.cartesian_step_m,
                                     motion_.max_joint_jump_rad, &checker, filter);
  };
  const motion::CartesianPath down = line_to(above.q, p_start_W, nullptr);
  if (!down.success) {
    plan.failure = "approach: " + down.failure;
    if (down.failed_q.size()) plan.failure += " (" + Names(checker.Contacts(down.failed_q)) + ")";
    return plan;
  }
  const motion::CartesianPath line = line_to(down.q.back(), p_end_W, &pushing);
  if (!line.success) {
    plan.failure = "push line: " + line.failure;
    return plan;
  }
  const motion::CartesianPath up = line_to(line.q.back(), p_end_W + up_m, &pushing);
  if (!up.success) {
    plan.failure = "retreat: " + up.failure;
    return plan;
  }
  const Eigen::VectorXd v_max = model_.tree.MaxVelocities();
  const double step = motion_.cartesian_step_m;
  plan.transit = transit.path;
  plan.trajectory = motion::TimeParameterize(down.q, v_max, motion_.velocity_scale, step / config_.approach_speed_mps);
  plan.trajectory.Append(motion::TimeParameterize(line.q, v_max, motion_.velocity_scale, step / config_.push_speed_mps));
  const size_t retreat_start = plan.trajectory.q.size() - 1;
  plan.trajectory.Append(motion::TimeParameterize(up.q, v_max, motion_.velocity_scale, step / config_.approach_speed_mps));
  const size_t rise = static_cast<size_t>(std::lround(config_.retreat_check_rise_m / step));
  plan.retreat_check_s = plan.trajectory.t_s[std::min(retreat_start + rise, plan.trajectory.q.size() - 1)];
  return plan;
}

void PushExecutor::RunKinematically(sim::World& world, const PushPlan& plan, PushResult& result) const {
  // the transit touches nothing, so the robot is placed above the push; then every physics step
  // moves its kinematic links along the trajectory and they push what they meet
  world.SetRobotPositions(plan.trajectory.q.front());
  const double dt = world.options().time_step_s;
  const int steps = static_cast<int>(std::ceil(plan.trajectory.duration_s() / dt));
  for (int k = 1; k <= steps; ++k) {
    // once up the retreat, the rest of it may touch nothing: then the robot goes to its end at once
    if (config_.retreat_clearance_m > 0.0 && (k - 1) * dt < plan.retreat_check_s && k * dt >= plan.retreat_check_s &&
        RestOfRetreatIsClear(world, plan.trajectory, (k - 1) * dt)) {
      world.SetRobotPositions(plan.trajectory.q.back());
      result.retreat_skipped_s = (steps - k + 1) * dt;
      break;
    }
    world.MoveRobotTo(plan.trajectory.At(k * dt));
    world.Step(1);
  }
  world.Settle(config_.settle_s);
  result.simulated_s = world.time_s();
  world.ReadBack(result.scene_after);
}

void PushExecutor::RunPhysically(const scene::Scene& scene, const PushPlan& plan, PushResult& result) const {
  // the arm's motors follow the push at its planned speeds from above its start (the transit runs
  // above everything: the arm starts there); the push stops when the contact force on the robot
  // passes the panda's collision threshold, as the real robot's reflex does
  sim::WorldOptions options;
  options.start_asleep = config_.scene_starts_at_rest;
  execute::PhysicalArm arm(model_, scene, execute_, plan.trajectory.q.front(), options);
  arm.set_watch_contacts(false);  // a push touches cubes by design; the bin image judges walls
  arm.set_force_limit_n(execute_.collision_force_threshold_n);
  const double dt = arm.world().options().time_step_s;
  const int steps = static_cast<int>(std::ceil(plan.trajectory.duration_s() / dt));
  Eigen::VectorXd q_prev = plan.trajectory.At(0.0);
  for (int k = 1; k <= steps; ++k) {
    // once up the retreat, with nothing moving fast enough to reach the hand, the push is over
    if (config_.retreat_clearance_m > 0.0 && (k - 1) * dt >= plan.retreat_check_s &&
        arm.world().FastestBodySpeed() * (plan.trajectory.duration_s() - (k - 1) * dt) < config_.retreat_clearance_m) {
      result.retreat_skipped_s = (steps - k + 1) * dt;
      break;
    }
    const Eigen::VectorXd q = plan.trajectory.At(k * dt);
    if (!arm.StepTo(q, (q - q_prev) / dt, "push")) break;
    q_prev = q;
  }
  for (const execute::FailureEvent& f : arm.failures()) {
    if (f.kind == execute::Failure::kForceLimit) {
      result.force_limited = true;
      result.force_limit_reason = "force limit: " + f.what;
    } else if (result.force_limit_reason.empty()) {
      // a tracking error: the arm could not follow the push
      result.force_limited = true;
      result.force_limit_reason = std::string(execute::ToString(f.kind)) + ": " + f.what;
    }
  }
  arm.Settle();
  result.simulated_s = arm.simulated_s();
  arm.ReadBack(result.scene_after);
}

PushResult PushExecutor::Execute(const scene::Scene& scene, const PushAction& action, const Eigen::VectorXd& q_robot,
                                 const perception::Observation* before) {
  CheckAction(config_.grid, action);
  PushResult result;
  result.action = action;
  result.epsilon = observer_.config().epsilon;
  result.scene_after = scene;
  result.q_after = q_robot;
  const Eigen::Vector2d s = config_.grid.CellCentre(action.sx, action.sy);
  const Eigen::Vector2d e = config_.grid.CellCentre(action.ex, action.ey);
  result.p_start_W = {s.x(), s.y(), config_.push_height_m};
  result.p_end_W = {e.x(), e.y(), config_.push_height_m};

  // observe before
  auto t_observe = Clock::now();
  const perception::Observation observed_before = before ? perception::Observation{} : observer_.Observe(scene);
  const perception::Observation& obs_before = before ? *before : observed_before;
  result.objects_before = obs_before.objects.clone();
  result.bin_before = obs_before.bin.clone();
  result.observe_s = Seconds(t_observe);

  // plan: transit to above the start, down, along the line, up
  const auto t_plan = Clock::now();
  sim::WorldOptions world_options;
  world_options.start_asleep = config_.scene_starts_at_rest;
  sim::World world(scene, &model_.tree, world_options);
  Eigen::VectorXd q_start = q_robot;
  if (model_.finger >= 0) q_start[model_.finger] = config_.finger_m;
  motion::RobotCollisionChecker checker(model_, world, motion_, q_start);
  motion::MotionPlanner planner(checker, motion_);
  // the check budget decides the transit; the clock is only the safety cap
  planner.set_time_limit_s(config_.transit_wall_cap_s);
  const robot::InverseKinematics ik(model_.tree, model_.base_link, model_.tool_link);
  // the hand and fingers push: along the line and on the way up they may touch blocks and walls
  const std::vector<std::string> pushing_links = {"panda_hand", "panda_leftfinger", "panda_rightfinger"};
  const sim::CollisionFilter pushing = checker.MakeFilter({}, pushing_links);

  const Eigen::Vector2d d = e - s;
  const double yaw0 = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
  // the closed gripper is symmetric under a half turn: try both hand yaws
  PushPlan plan;
  for (double yaw : {yaw0, yaw0 + M_PI}) {
    plan = PlanPushAtYaw(result.p_start_W, result.p_end_W, yaw, q_start, checker, planner, ik, pushing);
    result.transit_wall_capped = result.transit_wall_capped || plan.transit_wall_capped;
    if (plan.failure.empty()) break;
  }
  result.plan_s = Seconds(t_plan);
  if (result.transit_wall_capped) ++wall_capped_transits;

  if (!plan.failure.empty()) {
    result.valid_i = false;
    result.reason_i = plan.failure;
    result.valid_e = false;
    result.reason_e = "not executed: no motion plan";
    result.valid_c = true;
    result.objects_after = result.objects_before.clone();
    result.bin_after = result.bin_before.clone();
    result.observation_after = obs_before;
    return result;
  }
  result.valid_i = true;
  result.transit = plan.transit;
  result.trajectory = plan.trajectory;

  const auto t_sim = Clock::now();
  if (execute_.push_mode == execute::ExecutionMode::kPhysical) {
    RunPhysically(scene, plan, result);
  } else {
    RunKinematically(world, plan, result);
  }
  result.q_after = plan.trajectory.q.back();
  result.simulate_s = Seconds(t_sim);
  if (result.force_limited) {
    result.valid_i = false;
    result.reason_i = result.force_limit_reason;
  }

  // observe after and judge
  // observe after and judge
  t_observe = Clock::now();
  result.observation_after = observer_.Observe(result.scene_after);
  result.objects_after = result.observation_after.objects.clone();
  result.bin_after = result.observation_after.bin.clone();
  result.observe_s += Seconds(t_observe);
  result.objects_l2 = perception::ImageDifferenceL2(result.objects_before, result.objects_after);
  result.bin_l2 = perception::ImageDifferenceL2(result.bin_before, result.bin_after);
  result.valid_e = result.objects_l2 > result.epsilon;
  if (!result.valid_e) {
    result.reason_e = "the object image did not change (L2 " + std::to_string(result.objects_l2) + " <= epsilon " +
                      std::to_string(result.epsilon) + ")";
  }
  result.valid_c = result.bin_l2 <= result.epsilon;
  if (!result.valid_c) {
    result.reason_c = "the bin image changed (L2 " + std::to_string(result.bin_l2) + " > epsilon " +
                      std::to_string(result.epsilon) + "): a wall was hit";
    if (config_.reset_scene_after_wall_hit) {
      result.scene_after = scene;
      result.observation_after = obs_before;
      result.scene_reset = true;
    }
  }
  return result;
}

}  // namespace pushtamp::push
