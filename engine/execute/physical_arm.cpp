#include "engine/execute/physical_arm.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/common/error.h"
#include "engine/execute/joint_profile.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::execute {

namespace {

std::string Format(const char* fmt, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

// a held cube risen its own height and this much more is clear of what it rested on or touched
constexpr double kClearRise_m = 0.005;
constexpr double kGrandfatherDistance_m = 0.002;
// a contact with more force than this (a 100 g weight; it does not slide a cube of the scenes), or
// deeper than this, is a touch. a finger or a cube driven into something shows hundreds of newtons
constexpr double kTouchForce_n = 1.0;
constexpr double kTouchDepth_m = 0.0001;
// the force limit reads the contact force averaged over this long
constexpr double kForceWindow_s = 0.05;

double AngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

// the gripper: the link the fingers hang from and everything below it
std::set<int> GripperLinkSet(const robot::RobotModel& model) {
  std::set<int> out;
  if (model.finger < 0) return out;
  const auto& tree = model.tree;
  const int hand = tree.joints()[tree.JointIndex(tree.position_joint(model.finger).name)].parent_link;
  std::vector<int> stack{hand};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    out.insert(l);
    for (int j : tree.links()[l].child_joints) stack.push_back(tree.joints()[j].child_link);
  }
  return out;
}

}  // namespace

PhysicalArm::PhysicalArm(const robot::RobotModel& model, const scene::Scene& scene, const ExecuteConfig& config,
                         const Eigen::VectorXd& q_start)
    : PhysicalArm(model, scene, config, q_start, sim::WorldOptions{}) {}

PhysicalArm::PhysicalArm(const robot::RobotModel& model, const scene::Scene& scene, const ExecuteConfig& config,
                         const Eigen::VectorXd& q_start, sim::WorldOptions options)
    : model_(model), config_(config), scene_(scene) {
  if (q_start.size() != model.tree.num_positions()) throw Error("execute: the start configuration has the wrong size");
  if (model.finger < 0) throw Error("execute: the robot has no finger joint");
  if (model.arm.size() != 7 || config.max_torque_nm.size() != 7 || config.max_velocity_radps.size() != 7 ||
      config.max_acceleration_radps2.size() != 7) {
    throw Error("execute: the limits are for a 7-joint arm");
  }
  options.robot_dynamics = true;
  options.finger_pad_friction = config.pad_friction;
  options.solver_iterations = config.solver_iterations;
  world_ = std::make_unique<sim::World>(scene, &model.tree, options);
  world_->SetDriveGains(config.position_gain, config.velocity_gain);
  motor_effort_ = Eigen::VectorXd::Zero(model.tree.num_positions());
  for (size_t i = 0; i < model.arm.size(); ++i) motor_effort_[model.arm[i]] = config.max_torque_nm[static_cast<int>(i)];
  motor_effort_[model.finger] = config.grasp_force_n;
  world_->SetDriveLimits(motor_effort_);
  Eigen::VectorXd speed = Eigen::VectorXd::Constant(model.tree.num_positions(), 1.0);
  for (size_t i = 0; i < model.arm.size(); ++i) speed[model.arm[i]] = config.max_velocity_radps[static_cast<int>(i)];
  speed[model.finger] = config.finger_speed_mps;
  world_->SetDriveSpeedLimits(speed);
  world_->SetRobotPositions(q_start);
  q_cmd_ = q_start;
  finger_goal_m_ = q_start[model.finger];
  // what each body is, for the contact rules
  kinds_["floor"] = BodyKind::kFloor;
  for (const scene::Box& w : scene.walls) kinds_[w.name] = BodyKind::kWall;
  for (const scene::Box& b : scene.blocks) kinds_[b.name] = BodyKind::kBlock;
  kinds_[scene.plate.name] = BodyKind::kPlate;
  const std::set<int> gripper = GripperLinkSet(model);
  for (int l = 0; l < static_cast<int>(model.tree.links().size()); ++l) {
    kinds_[model.tree.links()[l].name] = gripper.count(l) ? BodyKind::kGripper : BodyKind::kRobot;
  }
  // the two fingers: the finger joint's link and the link of the joint that mimics it
  const auto& tree = model.tree;
  finger_links_.push_back(tree.links()[tree.position_joint(model.finger).child_link].name);
  for (const robot::Joint& j : tree.joints()) {
    if (j.mimic_index == model.finger) finger_links_.push_back(tree.links()[j.child_link].name);
  }
  if (finger_links_.size() != 2) throw Error("execute: the hand needs two fingers, one mimicking the other");
}

PhysicalArm::~PhysicalArm() = default;

void PhysicalArm::set_target(const std::string& block) {
  if (!block.empty() && (!kinds_.count(block) || kinds_.at(block) != BodyKind::kBlock)) {
    throw Error("execute: no cube named '" + block + "'");
  }
  if (block != target_) released_.clear();
  target_ = block;
}

PhysicalArm::BodyKind PhysicalArm::KindOf(const std::string& body) const {
  // every body of the world is named in kinds_; anything else is treated as fixed like a wall
  auto it = kinds_.find(body);
  return it == kinds_.end() ? BodyKind::kWall : it->second;
}

double PhysicalArm::simulated_s() const { return world_->time_s(); }

double PhysicalArm::finger_opening_m() const { return world_->robot_positions()[model_.finger]; }

double PhysicalArm::pad_gap_m() const {
  // the pads' inner faces: each finger's frame in the tool frame, along the closing axis
  const Eigen::Isometry3d X_TW = ToolPose().inverse();
  const double y_a = (X_TW * world_->BodyPose(finger_links_[0])).translation().y();
  const double y_b = (X_TW * world_->BodyPose(finger_links_[1])).translation().y();
  return std::abs(y_a - y_b);
}

Eigen::Isometry3d PhysicalArm::ToolPose() const { return model_.tree.LinkPose(world_->robot_positions(), model_.tool); }

void PhysicalArm::Fail(Failure kind, const std::string& what) {
  failures_.push_back(FailureEvent{kind, what, world_->time_s()});
  // the moment of the failure, for a replay to stop at
  if (trace_) trace_->SampleNow(*world_, last_phase_, trace_action_);
}

void PhysicalArm::WatchNeighbours() {
  watched_.clear();
  for (const scene::Box& b : scene_.blocks) {
    if (b.name != target_) watched_[b.name] = world_->BodyPose(b.name);
  }
}

bool PhysicalArm::CheckNeighbours(const std::string& phase) {
  for (const auto& [name, X_before] : watched_) {
    const Eigen::Isometry3d X_now = world_->BodyPose(name);
    const double moved_m = (X_now.translation() - X_before.translation()).norm();
    const double turned_rad = AngleBetween(X_before, X_now);
    if (moved_m > config_.neighbour_tolerance_m || turned_rad > config_.neighbour_tolerance_rad) {
      Fail(Failure::kNeighbourDisturbed,
           phase + ": " + name + Format(" moved %.1f mm and turned %.3f rad", moved_m * 1000.0, turned_rad));
      return false;
    }
  }
  return true;
}

void PhysicalArm::WatchContacts(const std::string& phase) {
  const double plate_top_z = scene_.plate.p_WB.z() + scene_.plate.size_m.z() / 2.0;
  const std::vector<sim::Contact> contacts = world_->StepContacts(0.0);
  for (const sim::Contact& c : contacts) {
    const BodyKind ka = KindOf(c.body_a), kb = KindOf(c.body_b);
    const bool robot_a = ka == BodyKind::kRobot || ka == BodyKind::kGripper;
    const bool robot_b = kb == BodyKind::kRobot || kb == BodyKind::kGripper;
    const bool held_a = !held_.empty() && c.body_a == held_, held_b = !held_.empty() && c.body_b == held_;
    if (!robot_a && !robot_b && !held_a && !held_b) continue;
    // a touch counts once bullet pushed across it or the bodies are inside each other: a brush
    // the solver kept at zero depth with next to no force is no contact
    if (c.normal_force_n <= kTouchForce_n && c.distance_m > -kTouchDepth_m) continue;
    bool planned = false;
    if (robot_a || robot_b) {
      const std::string& other = robot_a ? c.body_b : c.body_a;
      const BodyKind link_kind = robot_a ? ka : kb;
      const std::string& link = robot_a ? c.body_a : c.body_b;
      // the base stands on the floor; the hand and pads touch the cube they grasp
      planned = (KindOf(other) == BodyKind::kFloor && link == model_.base_link) ||
                (link_kind == BodyKind::kGripper && !other.empty() && (other == target_ || other == held_));
    } else {
      const std::string& other = held_a ? c.body_b : c.body_a;
      const auto key = std::minmax(c.body_a, c.body_b);
      if (grandfathered_.count({key.first, key.second})) {
        // in contact when the grasp closed (the floor under it, a cube beside it): planned until the
        // cube has risen clear of it
        planned = true;
      } else if (placing_ && KindOf(other) == BodyKind::kPlate && c.p_W.z() >= plate_top_z - 0.001) {
        planned = true;
      }
    }
    if (!planned) {
      Fail(Failure::kUnplannedContact,
           phase + ": " + c.body_a + " / " + c.body_b +
               Format(" (%.1f mm deep, %.1f N)", -c.distance_m * 1000.0, c.normal_force_n));
      return;
    }
  }
}

void PhysicalArm::WatchRise() {
  // what the held cube rested on or touched at the grasp stops counting once it has risen clear
  if (!held_.empty() && world_->BodyPose(held_).translation().z() > held_start_z_m_ + held_height_m_ + kClearRise_m) {
    grandfathered_.clear();
  }
}

void PhysicalArm::WatchForce(const std::string& phase) {
  // the contact force on the robot, summed over every body it touches (the panda's reflex reads
  // the external force its joint torques imply; this is that force, from the contacts themselves)
  double total_n = 0.0;
  std::string biggest;
  double biggest_n = 0.0;
  const std::vector<sim::Contact> contacts = world_->StepContacts(0.0);
  // the hand's squeeze on a body between its pads is internal to the hand (equal and opposite on
  // the two fingers): both fingers touch it and its centre lies between them
  std::map<std::string, int> touched_by_fingers;
  for (const sim::Contact& c : contacts) {
    for (size_t f = 0; f < finger_links_.size(); ++f) {
      if (c.body_a == finger_links_[f]) touched_by_fingers[c.body_b] |= 1 << f;
      if (c.body_b == finger_links_[f]) touched_by_fingers[c.body_a] |= 1 << f;
    }
  }
  const Eigen::Isometry3d X_TW = ToolPose().inverse();
  const double y_a = (X_TW * world_->BodyPose(finger_links_[0])).translation().y();
  const double y_b = (X_TW * world_->BodyPose(finger_links_[1])).translation().y();
  auto squeezed = [&](const std::string& body) {
    auto it = touched_by_fingers.find(body);
    if (it == touched_by_fingers.end() || it->second != 3) return false;
    const double y = (X_TW * world_->BodyPose(body)).translation().y();
    return y > std::min(y_a, y_b) && y < std::max(y_a, y_b);
  };
  for (const sim::Contact& c : contacts) {
    const BodyKind ka = KindOf(c.body_a), kb = KindOf(c.body_b);
    const bool robot_a = ka == BodyKind::kRobot || ka == BodyKind::kGripper;
    const bool robot_b = kb == BodyKind::kRobot || kb == BodyKind::kGripper;
    if (robot_a == robot_b) continue;
    const std::string& link = robot_a ? c.body_a : c.body_b;
    const std::string& other = robot_a ? c.body_b : c.body_a;
    if (link == model_.base_link) continue;
    if ((link == finger_links_[0] || link == finger_links_[1]) && KindOf(other) == BodyKind::kBlock && squeezed(other)) {
      continue;
    }
    total_n += c.normal_force_n;
    if (c.normal_force_n > biggest_n) {
      biggest_n = c.normal_force_n;
      biggest = robot_a ? c.body_b : c.body_a;
    }
  }
  // averaged over the last 50 ms, as the robot's estimate of its external force is filtered: the
  // one-step spike of a finger meeting a cube is no reflex
  recent_force_n_.push_back(total_n);
  const size_t window = static_cast<size_t>(std::max(1.0, std::round(kForceWindow_s / world_->options().time_step_s)));
  while (recent_force_n_.size() > window) recent_force_n_.pop_front();
  double mean_n = 0.0;
  for (double f : recent_force_n_) mean_n += f;
  mean_n /= static_cast<double>(recent_force_n_.size());
  if (mean_n > force_limit_n_) {
    Fail(Failure::kForceLimit,
         phase + Format(": %.0f N on the robot over 50 ms (threshold %.0f N), most from ", mean_n, force_limit_n_) + biggest);
  }
}

void PhysicalArm::WatchHeld(const std::string& phase) {
  if (held_.empty()) return;
  const Eigen::Isometry3d X_TB = ToolPose().inverse() * world_->BodyPose(held_);
  const double moved_m = (X_TB.translation() - X_TB_held_.translation()).norm();
  const double turned_rad = AngleBetween(X_TB_held_, X_TB);
  // the cube turns into line with the pads and settles in them once it leaves its supports (the
  // floor, a neighbour): slip counts from 0.1 s after that
  if (!settled_in_hand_) {
    free_steps_ = grandfathered_.empty() ? free_steps_ + 1 : 0;
    if (free_steps_ * world_->options().time_step_s >= 0.1) {
      settled_in_hand_ = true;
      X_TB_held_ = X_TB;
    }
  }
  if (moved_m > config_.drop_distance_m) {
    Fail(Failure::kDropped, phase + ": " + held_ + Format(" is %.0f mm from where the hand held it", moved_m * 1000.0));
  } else if (settled_in_hand_ && (moved_m > config_.slip_tolerance_m || turned_rad > config_.slip_tolerance_rad)) {
    Fail(Failure::kSlip,
         phase + ": " + held_ + Format(" slid %.1f mm and turned %.3f rad in the hand", moved_m * 1000.0, turned_rad));
  }
}

void PhysicalArm::WatchReleased(const std::string& phase) {
  if (released_.empty()) return;
  const Eigen::Isometry3d X_now = world_->BodyPose(released_);
  const double moved_m = (X_now.translation() - X_W_released_.translation()).norm();
  const double turned_rad = AngleBetween(X_W_released_, X_now);
  if (moved_m > config_.neighbour_tolerance_m || turned_rad > config_.neighbour_tolerance_rad) {
    Fail(Failure::kReleaseFailed, phase + ": " + released_ +
                                      Format(" moved %.1f mm and turned %.3f rad after the hand let it go", moved_m * 1000.0,
                                             turned_rad));
  }
}

bool PhysicalArm::StepTo(const Eigen::VectorXd& q_des, const Eigen::VectorXd& v_des, const std::string& phase) {
  if (failed()) return false;
  Eigen::VectorXd q = q_des, v = v_des;
  // the hand: its motor drives the fingers toward the goal no faster than the hand's speed (the
  // motor's speed limit); stopped on a cube it presses with its force limit
  q[model_.finger] = finger_goal_m_;
  v[model_.finger] = 0.0;
  world_->DriveRobot(q, v);
  world_->Step(1);
  ++steps_;
  q_cmd_ = q;
  if (trace_) {
    if (phase != last_phase_) last_phase_ = phase;  // what a failure's frame is named after
    Trace(phase);
  }
  // tracking and effort of the arm
  const Eigen::VectorXd& measured = world_->robot_positions();
  const Eigen::VectorXd effort = world_->RobotEfforts();
  double worst = 0.0;
  int worst_joint = 0;
  for (size_t i = 0; i < model_.arm.size(); ++i) {
    const int k = model_.arm[i];
    const double e = std::abs(measured[k] - q[k]);
    if (e > worst) {
      worst = e;
      worst_joint = static_cast<int>(i);
    }
    const double frac = std::abs(effort[k]) / config_.max_torque_nm[static_cast<int>(i)];
    max_torque_fraction_ = std::max(max_torque_fraction_, frac);
  }
  max_tracking_error_rad_ = std::max(max_tracking_error_rad_, worst);
  if (worst > config_.tracking_tolerance_rad) {
    Fail(Failure::kTrackingError, phase + ": joint " + std::to_string(worst_joint + 1) +
                                      Format(" is %.3f rad from its trajectory (tolerance %.3f)", worst,
                                             config_.tracking_tolerance_rad));
    return false;
  }
  if (watch_contacts_) WatchContacts(phase);
  if (!failed()) WatchRise();
  if (!failed() && force_limit_n_ > 0.0) WatchForce(phase);
  if (!failed()) WatchHeld(phase);
  if (!failed() && watch_contacts_) WatchReleased(phase);
  return !failed();
}

bool PhysicalArm::Move(const std::vector<Eigen::VectorXd>& path, const std::string& phase) {
  return Move(path, phase, config_.velocity_scale);
}

bool PhysicalArm::Move(const std::vector<Eigen::VectorXd>& path, const std::string& phase, double velocity_scale) {
  if (failed()) return false;
  if (path.empty()) return true;
  if (!(velocity_scale > 0.0 && velocity_scale <= 1.0)) throw Error("execute: a velocity scale lies in (0, 1]");
  Eigen::VectorXd vmax(7), amax(7);
  for (int i = 0; i < 7; ++i) {
    vmax[i] = config_.max_velocity_radps[i] * velocity_scale;
    amax[i] = config_.max_acceleration_radps2[i] * config_.acceleration_scale;
  }
  std::vector<Eigen::VectorXd> p = path;
  // the path starts where the last command left the arm (the finger entry is the hand's)
  for (Eigen::VectorXd& q : p) q[model_.finger] = q_cmd_[model_.finger];
  const JointSamples samples = ProfilePath(p, model_.arm, vmax, amax, world_->options().time_step_s,
                                           CornerBlend{config_.corner_blend_s, config_.corner_deviation_rad});
  for (size_t k = 0; k < samples.q.size(); ++k) {
    if (!StepTo(samples.q[k], samples.v[k], phase)) return false;
  }
  return true;
}

double PhysicalArm::BlockWidthAcrossPads(const std::string& block) const {
  const scene::Box* box = nullptr;
  for (const scene::Box& b : scene_.blocks) {
    if (b.name == block) box = &b;
  }
  if (!box) throw Error("execute: no cube named '" + block + "'");
  if (!box->is_box()) {
    throw Error("execute: block '" + block + "' is a " + scene::ShapeKindName(box->shape.kind) +
                "; the hand's width across the pads is known for boxes only");
  }
  // the box turns into line with the pads: its extent along the face axis nearest the closing
  // axis (the tool's y)
  const Eigen::Vector3d y_W = ToolPose().linear().col(1);
  const Eigen::Matrix3d R_WB = world_->BodyPose(block).linear();
  int nearest = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(R_WB.col(i).dot(y_W)) > std::abs(R_WB.col(nearest).dot(y_W))) nearest = i;
  }
  const double w = box->size_m[nearest];
  return w;
}

bool PhysicalArm::Grasp(const std::string& block, const std::string& phase) {
  if (failed()) return false;
  set_target(block);
  world_->SetFingerPadAnchors(true);
  const double width_m = BlockWidthAcrossPads(block);
  finger_goal_m_ = 0.0;
  const Eigen::VectorXd hold = q_cmd_;
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(hold.size());
  const double dt = world_->options().time_step_s;
  const int max_steps = static_cast<int>(std::ceil(config_.grasp_close_timeout_s / dt));
  // close until the fingers have stood still for 20 ms (or are shut)
  int quiet = 0;
  double last = finger_opening_m();
  for (int k = 0; k < max_steps && quiet < 5; ++k) {
    if (!StepTo(hold, still, phase)) return false;
    const double now = finger_opening_m();
    quiet = std::abs(now - last) < 0.05 * config_.finger_speed_mps * dt && now < hold[model_.finger] - 1e-4 ? quiet + 1 : 0;
    last = now;
    if (now < 1e-4) break;
  }
  return TakeHold(block, width_m, phase);
}

bool PhysicalArm::Hold(const std::string& block, const std::string& phase) {
  if (failed()) return false;
  set_target(block);
  world_->SetFingerPadAnchors(true);
  finger_goal_m_ = 0.0;
  return TakeHold(block, BlockWidthAcrossPads(block), phase);
}

bool PhysicalArm::TakeHold(const std::string& block, double width_m, const std::string& phase) {
  const Eigen::VectorXd hold = q_cmd_;
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(hold.size());
  const double dt = world_->options().time_step_s;
  // the pads stopped: the hand's motor presses on with its force limit; the grip builds up before
  // the arm moves on
  for (int k = 0; k < static_cast<int>(std::ceil(0.1 / dt)); ++k) {
    if (!StepTo(hold, still, phase)) return false;
  }
  const double gap_m = pad_gap_m();
  const Eigen::Isometry3d X_TB = ToolPose().inverse() * world_->BodyPose(block);
  if (gap_m < width_m - config_.grasp_gap_tolerance_m) {
    Fail(Failure::kGraspMissed, phase + Format(": the fingers closed to %.1f mm, the cube is %.1f mm across", gap_m * 1000.0,
                                               width_m * 1000.0));
    return false;
  }
  if (X_TB.translation().norm() > 0.5 * width_m + config_.drop_distance_m) {
    Fail(Failure::kGraspMissed, phase + Format(": the cube is %.0f mm from the tool centre", X_TB.translation().norm() * 1000.0));
    return false;
  }
  held_ = block;
  held_start_z_m_ = world_->BodyPose(block).translation().z();
  held_height_m_ = 0.0;
  for (const scene::Box& box : scene_.blocks) {
    if (box.name == block) held_height_m_ = box.size_m.z();
  }
  X_TB_held_ = X_TB;
  settled_in_hand_ = false;
  free_steps_ = 0;
  // what the cube touches now, or comes within 2 mm of (the floor, a neighbour), is
  // planned until the cube has risen clear of it
  grandfathered_.clear();
  for (const sim::Contact& c : world_->StepContacts(kGrandfatherDistance_m)) {
    if (c.body_a != block && c.body_b != block) continue;
    const BodyKind other = KindOf(c.body_a == block ? c.body_b : c.body_a);
    if (other == BodyKind::kRobot || other == BodyKind::kGripper) continue;
    const auto key = std::minmax(c.body_a, c.body_b);
    grandfathered_.insert({key.first, key.second});
  }
  // bullet's box-box test gives no point between boxes exactly face to face (as physics leaves
  // cubes that were pushed apart): a cube beside it at the same height whose footprint comes
  // within the distance is a neighbour it touches too
  const scene::Box* held_box = nullptr;
  for (const scene::Box& box : scene_.blocks) {
    if (box.name == block) held_box = &box;
  }
  if (held_box) {
    scene::Box now = *held_box;
    now.set_X_WB(world_->BodyPose(block));
    for (const scene::Box& other : scene_.blocks) {
      if (other.name == block) continue;
      scene::Box there = other;
      there.set_X_WB(world_->BodyPose(other.name));
      if (std::abs(there.p_WB.z() - now.p_WB.z()) >= 0.5 * (there.size_m.z() + now.size_m.z())) continue;
      if (scene::FootprintGap_m(now, there) >= kGrandfatherDistance_m) continue;
      const auto key = std::minmax(block, other.name);
      grandfathered_.insert({key.first, key.second});
    }
  }
  return true;
}

bool PhysicalArm::Release(double opening_m, const std::string& phase) {
  if (failed()) return false;
  finger_goal_m_ = std::clamp(opening_m, 0.0, config_.max_opening_m);
  const std::string letting_go = held_;
  // no anchored pad contact may drag the cube as the pads leave it (world.h); anchors are back on
  // for the next grasp
  if (!letting_go.empty()) world_->SetFingerPadAnchors(false);
  held_.clear();
  released_.clear();
  grandfathered_.clear();
  const Eigen::VectorXd hold = q_cmd_;
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(hold.size());
  const double dt = world_->options().time_step_s;
  const int max_steps = static_cast<int>(std::ceil(config_.grasp_close_timeout_s / dt));
  for (int k = 0; k < max_steps; ++k) {
    if (!StepTo(hold, still, phase)) return false;
    if (std::abs(finger_opening_m() - finger_goal_m_) < 2e-4) break;
  }
  // from here on the cube lies where the hand let it go: it is watched until the next target
  if (!letting_go.empty()) {
    released_ = letting_go;
    X_W_released_ = world_->BodyPose(letting_go);
  }
  return true;
}

void PhysicalArm::set_finger_goal(double opening_m) { finger_goal_m_ = std::clamp(opening_m, 0.0, config_.max_opening_m); }

void PhysicalArm::StepHolding() {
  world_->DriveRobot(q_cmd_, Eigen::VectorXd::Zero(q_cmd_.size()));
  world_->Step(1);
  ++steps_;
  Trace(last_phase_.empty() ? "holding" : last_phase_);
}

void PhysicalArm::Settle() {
  const Eigen::VectorXd hold = q_cmd_;
  world_->DriveRobot(hold, Eigen::VectorXd::Zero(hold.size()));
  if (!trace_) {
    world_->Settle(config_.settle_s);
    return;
  }
  trace_action_ = -1;
  world_->Settle(config_.settle_s, sim::kSettleSpeedTolerance_mps, [this] { Trace("settle"); });
}

void PhysicalArm::StartTrace(double rate_hz) {
  trace_ = std::make_unique<TraceRecorder>(rate_hz, scene_);
  Trace("start");
}

std::optional<ExecutionTrace> PhysicalArm::TakeTrace() {
  if (!trace_) return std::nullopt;
  std::optional<ExecutionTrace> out = trace_->Finish(*world_, failures_);
  trace_.reset();
  return out;
}

sim::SettleResult PhysicalArm::Settle(double max_time_s) {
  world_->DriveRobot(q_cmd_, Eigen::VectorXd::Zero(q_cmd_.size()));
  return world_->Settle(max_time_s);
}

void PhysicalArm::Recover() {
  if (failures_.empty()) return;
  bool dropped = false;
  for (const FailureEvent& f : failures_) dropped = dropped || f.kind == Failure::kDropped;
  failures_.clear();
  recent_force_n_.clear();
  // the arm holds where it stopped; the hand keeps its command
  q_cmd_ = world_->robot_positions();
  q_cmd_[model_.finger] = finger_goal_m_;
  if (held_.empty()) return;
  if (dropped) {
    held_.clear();
    grandfathered_.clear();
  } else {
    // a cube that slipped is held where it is now
    X_TB_held_ = ToolPose().inverse() * world_->BodyPose(held_);
  }
}

void PhysicalArm::ReadBack(scene::Scene& scene) const { world_->ReadBack(scene); }

}  // namespace pushtamp::execute
