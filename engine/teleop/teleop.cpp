#include "engine/teleop/teleop.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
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
    : model_(model), options_(options), ik_(model.tree, model.base_link, model.tool_link) {
  if (snapshot.q.size() != model_.tree.num_positions()) {
    throw Error("teleop: expected " + std::to_string(model_.tree.num_positions()) + " joint positions, got " +
                std::to_string(snapshot.q.size()));
  }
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
  scene_ = snapshot.scene;
  world_ = std::make_unique<sim::World>(scene_, &model_.tree);
  q_ = snapshot.q;
  world_->SetRobotPositions(q_);
  held_ = snapshot.held;
  if (held_) world_->Attach(held_->block, model_.tool_link, held_->X_TB);
  time_s_ = snapshot.time_s;
  stepped_ = false;
}

scene::Scene Teleop::Scene() const {
  // a world not yet stepped holds the scene it was built from (bullet's read-back would round it)
  if (!stepped_) return scene_;
  scene::Scene s = scene_;
  world_->ReadBack(s);
  return s;
}

Snapshot Teleop::State() const { return Snapshot{Scene(), q_, held_, time_s_}; }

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

MoveResult Teleop::MoveTo(const Eigen::VectorXd& q_target) {
  MoveResult r;
  const double dt = world_->options().time_step_s;
  const Eigen::VectorXd v_max = model_.tree.MaxVelocities();
  const Eigen::VectorXd dq = q_target - q_;
  int n = 0;
  for (int i = 0; i < dq.size(); ++i) {
    const double v = (v_max[i] > 0.0 ? v_max[i] : 1.0) * options_.speed_fraction;
    n = std::max(n, static_cast<int>(std::ceil(std::abs(dq[i]) / (v * dt) - 1e-9)));
  }
  const Eigen::VectorXd q0 = q_;
  // the links follow the interpolated configuration one step at a time, pushing what they meet
  if (n > 0 || options_.settle_steps > 0) stepped_ = true;
  for (int k = 1; k <= n; ++k) {
    q_ = k == n ? q_target : Eigen::VectorXd(q0 + dq * (static_cast<double>(k) / n));
    world_->MoveRobotTo(q_);
    world_->Step(1);
  }
  if (options_.settle_steps > 0) world_->Step(options_.settle_steps);
  r.steps = n + options_.settle_steps;
  time_s_ += r.steps * dt;
  r.ok = true;
  return r;
}

MoveResult Teleop::JogJoint(int arm_joint, double delta_rad) {
  if (arm_joint < 0 || arm_joint >= static_cast<int>(model_.arm.size())) {
    throw Error("teleop: arm joint " + std::to_string(arm_joint) + " out of range 0.." +
                std::to_string(model_.arm.size() - 1));
  }
  const int i = model_.arm[arm_joint];
  const robot::Joint& j = model_.tree.position_joint(i);
  Eigen::VectorXd q = q_;
  q[i] = std::clamp(q_[i] + delta_rad, j.lower, j.upper);
  if (q[i] == q_[i]) return {false, "joint " + j.name + " is at its limit", 0};
  return MoveTo(q);
}

MoveResult Teleop::MoveArmTo(const Eigen::VectorXd& q_arm) {
  if (q_arm.size() != static_cast<int>(model_.arm.size())) {
    throw Error("teleop: expected " + std::to_string(model_.arm.size()) + " arm joint positions, got " +
                std::to_string(q_arm.size()));
  }
  Eigen::VectorXd q = q_;
  for (size_t k = 0; k < model_.arm.size(); ++k) {
    const robot::Joint& j = model_.tree.position_joint(model_.arm[k]);
    q[model_.arm[k]] = std::clamp(q_arm[static_cast<int>(k)], j.lower, j.upper);
  }
  return MoveTo(q);
}

MoveResult Teleop::JogTool(const Eigen::Vector3d& dp_W, double dyaw_rad) {
  const Eigen::Isometry3d X_WT = ToolPose();
  Eigen::Isometry3d X_target = X_WT;
  X_target.translation() += dp_W;
  X_target.linear() = Eigen::AngleAxisd(dyaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_WT.linear();
  const robot::IkResult ik = ik_.Solve(X_target, q_, options_.ik);
  if (!ik.success) return {false, "no ik solution near the current configuration (joint limits or reach)", 0};
  const double step = (model_.ArmPositions(ik.q) - q_arm()).cwiseAbs().maxCoeff();
  if (step > options_.max_ik_joint_step_rad) {
    return {false, "ik would move a joint " + std::to_string(step) + " rad at once", 0};
  }
  Eigen::VectorXd q = ik.q;
  if (model_.finger >= 0) q[model_.finger] = q_[model_.finger];
  return MoveTo(q);
}

std::optional<double> Teleop::ContactOpening(const scene::Box& block) const {
  if (model_.finger < 0) return std::nullopt;
  const Eigen::Isometry3d X_TB = ToolPose().inverse() * world_->BodyPose(block.name);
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
    const double d = (world_->BodyPose(b.name).translation() - p_WT).norm();
    if (!best || d < best_d) {
      best = b.name;
      best_d = d;
    }
  }
  return best;
}

MoveResult Teleop::SetGripper(double finger_m_target) {
  if (model_.finger < 0) return {false, "the robot has no gripper", 0};
  if (held_) return {false, "a cube is held: release it first", 0};
  const robot::Joint& j = model_.tree.position_joint(model_.finger);
  double target = std::clamp(finger_m_target, j.lower, j.upper);
  // closing stops where the pads touch a cube between them
  if (target < finger_m()) {
    for (const scene::Box& b : scene_.blocks) {
      if (const auto c = ContactOpening(b)) target = std::max(target, std::min(*c, finger_m()));
    }
  }
  Eigen::VectorXd q = q_;
  q[model_.finger] = target;
  return MoveTo(q);
}

MoveResult Teleop::Grasp() {
  if (held_) return {false, "already holding " + held_->block, 0};
  const std::optional<std::string> cube = CubeBetweenFingers();
  if (!cube) return {false, "no cube between the fingers", 0};
  const scene::Box& b = *scene_.FindBlock(*cube);
  Eigen::VectorXd q = q_;
  q[model_.finger] = std::min(*ContactOpening(b), finger_m());
  MoveResult r = MoveTo(q);
  // the cube is held where it is now, relative to the tool
  const Eigen::Isometry3d X_TB = ToolPose().inverse() * world_->BodyPose(*cube);
  world_->Attach(*cube, model_.tool_link, X_TB);
  held_ = Held{*cube, X_TB};
  return r;
}

MoveResult Teleop::Release() {
  if (!held_) return {false, "no cube is held", 0};
  world_->Detach(held_->block);
  held_.reset();
  const robot::Joint& j = model_.tree.position_joint(model_.finger);
  Eigen::VectorXd q = q_;
  q[model_.finger] = std::clamp(std::max(options_.open_finger_m, finger_m()), j.lower, j.upper);
  MoveResult r = MoveTo(q);
  // the cube drops and comes to rest
  stepped_ = true;
  const sim::SettleResult s = world_->Settle(options_.release_settle_s);
  const int steps = static_cast<int>(std::lround(s.simulated_s / world_->options().time_step_s));
  r.steps += steps;
  time_s_ += s.simulated_s;
  return r;
}

MoveResult Teleop::Wait(int steps) {
  if (steps < 0) throw Error("teleop: wait needs steps >= 0, got " + std::to_string(steps));
  if (steps > 0) stepped_ = true;
  world_->Step(steps);
  time_s_ += steps * world_->options().time_step_s;
  return {true, "", steps};
}

MoveResult Teleop::Push(push::PushExecutor& executor, const push::PushAction& action, push::PushResult* result) {
  if (held_) return {false, "a cube is held: release it before pushing", 0};
  push::CheckAction(executor.config().grid, action);
  push::PushResult r = executor.Execute(Scene(), action, q_);
  MoveResult out;
  out.ok = r.valid_i;
  out.reason = r.reason_i;
  out.steps = static_cast<int>(std::lround(r.simulated_s / world_->options().time_step_s));
  Reset({r.scene_after, r.q_after.size() == q_.size() ? r.q_after : q_, std::nullopt, time_s_ + r.simulated_s});
  if (result) *result = std::move(r);
  return out;
}

}  // namespace pushtamp::teleop
