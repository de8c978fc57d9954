#include "engine/teleop/teleop.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/execute/failure.h"
#include "engine/push/push_executor.h"

namespace pushtamp::teleop {

namespace {

// the axis-aligned half extents, in frame F, of a box of size_m rotated by R_FB
Eigen::Vector3d HalfExtents(const Eigen::Matrix3d& R_FB, const Eigen::Vector3d& size_m) {
  return R_FB.cwiseAbs() * (size_m / 2.0);
}

// the overlap of [a0, a1] and [b0, b1]
double Overlap(double a0, double a1, double b0, double b1) { return std::min(a1, b1) - std::max(a0, b0); }

}  // namespace

Teleop::Teleop(const robot::RobotModel& model, const scene::Scene& scene, const TeleopOptions& options)
    : Teleop(model,
             Snapshot{scene, model.FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7),
                                                 scene.robot.finger_m),
                      std::nullopt, 0.0},
             options) {}

Teleop::Teleop(const robot::RobotModel& model, const Snapshot& snapshot, const TeleopOptions& options)
    : model_(model), options_(options), ik_(model.tree, model.base_link, model.tool_link),
      config_(execute::DefaultExecuteConfig()) {
  if (snapshot.q.size() != model_.tree.num_positions()) {
    throw Error("teleop: expected " + std::to_string(model_.tree.num_positions()) + " joint positions, got " +
                std::to_string(snapshot.q.size()));
  }
  // the teleoperator's moves at speed_fraction of the velocity limits
  config_.velocity_scale = options_.speed_fraction;
  // the finger pad: the first collision box of the finger joint's link, fingers closed
  if (model_.finger >= 0) {
    const robot::Joint& fj = model_.tree.position_joint(model_.finger);
    const robot::Link& fl = model_.tree.links()[fj.child_link];
    for (const robot::Shape& s : fl.collisions) {
      if (s.kind != robot::Shape::Kind::kBox) continue;
      Eigen::VectorXd q0 = snapshot.q;
      q0[model_.finger] = 0.0;
      const std::vector<Eigen::Isometry3d> X_WL = model_.tree.LinkPoses(q0);
      const Eigen::Isometry3d X_TS = X_WL[model_.tool].inverse() * X_WL[fj.child_link] * s.X_LS;
      pad_centre_T_ = X_TS.translation();
      pad_half_m_ = HalfExtents(X_TS.linear(), s.box_size_m);
      break;
    }
  }
  Build(snapshot);
}

Teleop::~Teleop() = default;

void Teleop::Build(const Snapshot& snapshot) {
  auto arm = std::make_unique<execute::PhysicalArm>(model_, snapshot.scene, config_, snapshot.q);
  // a teleoperator touches and pushes cubes on purpose: no contact rules, but the collision
  // reflex (the contact force on the robot, the grip's own squeeze aside) and the tracking of
  // every joint stop it as they would the real robot; the held cube is watched
  arm->set_watch_contacts(false);
  arm->set_force_limit_n(options_.collision_force_n);
  if (snapshot.held) {
    // the cube between the pads where the scene has it, the fingers at the snapshot's opening:
    // the hand's motor closes on it with its force and the grip builds up
    if (!arm->Hold(snapshot.held->block, "hold " + snapshot.held->block)) {
      const execute::FailureEvent& f = arm->failures().front();
      throw Error("teleop: the snapshot holds " + snapshot.held->block + " but the fingers do not: " +
                  execute::ToString(f.kind) + ": " + f.what);
    }
  }
  // nothing changed until the new world stands
  arm_ = std::move(arm);
  scene_ = snapshot.scene;
  start_ = snapshot;
  q_ = snapshot.q;
  held_ = snapshot.held;
  time_s_ = snapshot.time_s;
  stepped_ = false;
}

scene::Scene Teleop::Scene() const {
  // a world not yet stepped holds the scene it was built from (bullet's read-back would round it)
  if (!stepped_) return scene_;
  scene::Scene s = scene_;
  arm_->ReadBack(s);
  return s;
}

Snapshot Teleop::State() const {
  if (!stepped_) return Snapshot{start_.scene, start_.q, start_.held, time_s_};
  std::optional<Held> held;
  if (held_) held = Held{held_->block, ToolPose().inverse() * world().BodyPose(held_->block)};
  return Snapshot{Scene(), q_, held, time_s_};
}

void Teleop::Rebase() { Reset(State()); }

void Teleop::Reset(const Snapshot& snapshot) {
  // through json, so a world rebuilt from a recorded snapshot starts from the same bits
  Snapshot s = SnapshotFromJson(ToJson(snapshot), "teleop state");
  if (s.q.size() != model_.tree.num_positions()) {
    throw Error("teleop: expected " + std::to_string(model_.tree.num_positions()) + " joint positions, got " +
                std::to_string(s.q.size()));
  }
  Build(s);
}

template <typename F>
MoveResult Teleop::Run(F motion) {
  MoveResult r;
  const double dt = world().options().time_step_s;
  const double t0_s = arm_->simulated_s();
  r.ok = motion();
  r.steps = static_cast<int>(std::lround((arm_->simulated_s() - t0_s) / dt));
  time_s_ += r.steps * dt;
  if (r.steps > 0) {
    stepped_ = true;
    q_ = world().robot_positions();
  }
  if (!r.ok) {
    const execute::FailureEvent& f = arm_->failures().front();
    r.reason = std::string(execute::ToString(f.kind)) + ": " + f.what;
    // the robot stopped; recovered, it holds there and takes the next command
    arm_->Recover();
    if (held_ && arm_->held().empty()) held_.reset();
  }
  return r;
}

MoveResult Teleop::MoveTo(const Eigen::VectorXd& q_target) {
  const Eigen::VectorXd q_from = arm_->commanded();
  return Run([&] {
    if (!arm_->Move({q_from, q_target}, "teleop move")) return false;
    const Eigen::VectorXd still = Eigen::VectorXd::Zero(q_target.size());
    for (int k = 0; k < options_.settle_steps; ++k) {
      if (!arm_->StepTo(arm_->commanded(), still, "teleop settle")) return false;
    }
    return true;
  });
}

MoveResult Teleop::JogJoint(int arm_joint, double delta_rad) {
  if (arm_joint < 0 || arm_joint >= static_cast<int>(model_.arm.size())) {
    throw Error("teleop: arm joint " + std::to_string(arm_joint) + " out of range 0.." +
                std::to_string(model_.arm.size() - 1));
  }
  const int i = model_.arm[arm_joint];
  const robot::Joint& j = model_.tree.position_joint(i);
  // from where the arm is commanded to be (the measured joints lag it by the tracking error)
  Eigen::VectorXd q = q_commanded();
  q[i] = std::clamp(q[i] + delta_rad, j.lower, j.upper);
  if (std::abs(q[i] - q_commanded()[i]) < 1e-12) return {false, "joint " + j.name + " is at its limit", 0};
  return MoveTo(q);
}

MoveResult Teleop::MoveArmTo(const Eigen::VectorXd& q_arm) {
  if (q_arm.size() != static_cast<int>(model_.arm.size())) {
    throw Error("teleop: expected " + std::to_string(model_.arm.size()) + " arm joint positions, got " +
                std::to_string(q_arm.size()));
  }
  Eigen::VectorXd q = q_commanded();
  for (size_t k = 0; k < model_.arm.size(); ++k) {
    const robot::Joint& j = model_.tree.position_joint(model_.arm[k]);
    q[model_.arm[k]] = std::clamp(q_arm[static_cast<int>(k)], j.lower, j.upper);
  }
  return MoveTo(q);
}

MoveResult Teleop::JogTool(const Eigen::Vector3d& dp_W, double dyaw_rad) {
  // from the commanded tool pose, so jogs add up as the operator asked
  const Eigen::VectorXd& q_cmd = q_commanded();
  const Eigen::Isometry3d X_WT = model_.ToolPose(q_cmd);
  Eigen::Isometry3d X_target = X_WT;
  X_target.translation() += dp_W;
  X_target.linear() = Eigen::AngleAxisd(dyaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_WT.linear();
  const robot::IkResult ik = ik_.Solve(X_target, q_cmd, options_.ik);
  if (!ik.success) return {false, "no ik solution near the current configuration (joint limits or reach)", 0};
  const double step = (model_.ArmPositions(ik.q) - model_.ArmPositions(q_cmd)).cwiseAbs().maxCoeff();
  if (step > options_.max_ik_joint_step_rad) {
    return {false, "ik would move a joint " + std::to_string(step) + " rad at once", 0};
  }
  return MoveTo(ik.q);
}

std::optional<double> Teleop::ContactOpening(const scene::Box& block) const {
  if (model_.finger < 0) return std::nullopt;
  const Eigen::Isometry3d X_TB = ToolPose().inverse() * world().BodyPose(block.name);
  const Eigen::Vector3d p = X_TB.translation();
  const Eigen::Vector3d h = HalfExtents(X_TB.linear(), block.size_m);
  const Eigen::Vector3d& c = pad_centre_T_;
  const Eigen::Vector3d& ph = pad_half_m_;
  // the pads must overlap the cube across the fingers' width (x) and along their length (z)
  if (Overlap(p.x() - h.x(), p.x() + h.x(), c.x() - ph.x(), c.x() + ph.x()) < options_.min_pad_overlap_m) return std::nullopt;
  if (Overlap(p.z() - h.z(), p.z() + h.z(), c.z() - ph.z(), c.z() + ph.z()) < options_.min_pad_overlap_m) return std::nullopt;
  // and the cube must lie between the inner faces (at +-(opening + inner_0) along y), 1 mm slack
  const double inner0 = std::abs(c.y()) - ph.y();
  const double opening = finger_m() + inner0;
  if (std::abs(p.y()) + h.y() > opening + 0.001) return std::nullopt;
  return std::max(0.0, std::abs(p.y()) + h.y() - inner0);
}

std::optional<std::string> Teleop::CubeBetweenFingers() const {
  std::optional<std::string> best;
  double best_d = 0.0;
  const Eigen::Vector3d p_WT = ToolPose().translation();
  for (const scene::Box& b : scene_.blocks) {
    if (held_ && held_->block == b.name) continue;
    if (!ContactOpening(b)) continue;
    const double d = (world().BodyPose(b.name).translation() - p_WT).norm();
    if (!best || d < best_d) {
      best = b.name;
      best_d = d;
    }
  }
  return best;
}

bool Teleop::StepFingers(const std::string& phase) {
  const double dt = world().options().time_step_s;
  const double goal_m = arm_->commanded()[model_.finger];
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(q_.size());
  const int max_steps = static_cast<int>(std::ceil(config_.grasp_close_timeout_s / dt));
  // until the fingers are there, or have stood still for 20 ms (stopped on something)
  int quiet = 0;
  double last_m = arm_->finger_opening_m();
  for (int k = 0; k < max_steps && quiet < 5; ++k) {
    if (std::abs(arm_->finger_opening_m() - goal_m) < 2e-4) break;
    if (!arm_->StepTo(arm_->commanded(), still, phase)) return false;
    const double now_m = arm_->finger_opening_m();
    quiet = std::abs(now_m - last_m) < 0.05 * config_.finger_speed_mps * dt ? quiet + 1 : 0;
    last_m = now_m;
  }
  return true;
}

MoveResult Teleop::SetGripper(double finger_m_target) {
  if (model_.finger < 0) return {false, "the robot has no gripper", 0};
  if (held_) return {false, "a cube is held: release it first", 0};
  const robot::Joint& j = model_.tree.position_joint(model_.finger);
  const double target_m = std::clamp(finger_m_target, j.lower, std::min(j.upper, config_.max_opening_m));
  // the hand's motor drives the fingers there at its speed; closing, they stop on what they meet
  return Run([&] {
    arm_->set_finger_goal(target_m);
    // the first StepTo takes the goal into the command
    return arm_->StepTo(arm_->commanded(), Eigen::VectorXd::Zero(q_.size()), "gripper") && StepFingers("gripper");
  });
}

MoveResult Teleop::Grasp() {
  if (held_) return {false, "already holding " + held_->block, 0};
  // a grasp over nothing is refused before the hand moves (Close() closes on air)
  const std::optional<std::string> cube = CubeBetweenFingers();
  if (!cube) return {false, "no cube between the fingers", 0};
  MoveResult r = Run([&] { return arm_->Grasp(*cube, "grasp " + *cube); });
  if (r.ok) held_ = Held{*cube, ToolPose().inverse() * world().BodyPose(*cube)};
  return r;
}

MoveResult Teleop::Release() {
  if (!held_) return {false, "no cube is held", 0};
  const std::string cube = held_->block;
  held_.reset();
  const robot::Joint& j = model_.tree.position_joint(model_.finger);
  const double open_m = std::clamp(std::max(options_.open_finger_m, finger_m()), j.lower,
                                   std::min(j.upper, config_.max_opening_m));
  // the fingers open at the hand's speed, then the cube drops and comes to rest
  return Run([&] {
    if (!arm_->Release(open_m, "release " + cube)) return false;
    arm_->Settle(options_.release_settle_s);
    return true;
  });
}

MoveResult Teleop::Wait(int steps) {
  if (steps < 0) throw Error("teleop: wait needs steps >= 0, got " + std::to_string(steps));
  if (steps == 0) return {true, "", 0};
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(q_.size());
  return Run([&] {
    for (int k = 0; k < steps; ++k) {
      if (!arm_->StepTo(arm_->commanded(), still, "wait")) return false;
    }
    return true;
  });
}

MoveResult Teleop::Push(push::PushExecutor& executor, const push::PushAction& action, push::PushResult* result) {
  if (held_) return {false, "a cube is held: release it before pushing", 0};
  push::CheckAction(executor.config().grid, action);
  push::PushResult r = executor.Execute(Scene(), action, q_);
  MoveResult out;
  out.ok = r.valid_i;
  out.reason = r.reason_i;
  out.steps = static_cast<int>(std::lround(r.simulated_s / world().options().time_step_s));
  Reset({r.scene_after, r.q_after.size() == q_.size() ? r.q_after : q_, std::nullopt, time_s_ + r.simulated_s});
  if (result) *result = std::move(r);
  return out;
}

}  // namespace pushtamp::teleop
