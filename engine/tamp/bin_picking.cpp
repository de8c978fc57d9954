#include "engine/tamp/bin_picking.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <random>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/motion/cartesian_path.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/support.h"
#include "engine/sim/scene_census.h"

namespace pushtamp::tamp {

AlgorithmOptions MakeAlgorithmOptions(const TampConfig& config, Algorithm algorithm, double time_limit_s) {
  AlgorithmOptions o;
  o.algorithm = algorithm;
  o.time_limit_s = time_limit_s;
  o.search_sample_ratio = config.search_sample_ratio;
  o.initial_complexity = config.initial_complexity;
  o.eager_streams = config.eager_streams;
  o.negate_tests = config.negate_tests;
  o.search = pddl::SearchOptionsByName(config.search);
  return o;
}

scene::Box BoxAt(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB, const std::string& name) {
  scene::Box b;
  b.name = name;
  b.size_m = size_m;
  b.set_X_WB(X_WB);
  return b;
}

namespace internal {

ValuePtr MakeValue(Value v) { return std::make_shared<const Value>(std::move(v)); }

std::pair<Eigen::Vector3d, Eigen::Vector3d> BoxAabb(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d h = X.linear().cwiseAbs() * (size_m / 2.0);
  return {X.translation() - h, X.translation() + h};
}

}  // namespace internal

namespace {

using internal::BoxAabb;
ValuePtr Make(Value v) { return internal::MakeValue(std::move(v)); }

// after a peel the cube rises straight until its bottom is this far above where its top was
constexpr double kPeelClearRise_m = 0.01;

}  // namespace

BinPickingStreams::BinPickingStreams(const robot::RobotModel& model, const scene::Scene& scene,
                                     const TampConfig& config, const motion::MotionConfig& motion)
    : model_(model), scene_(scene), config_(config), motion_(motion),
      ik_(model.tree, model.base_link, model.tool_link) {
  // the grasp and placement streams know a cube's faces and edge only (issue 29)
  for (const scene::Box& b : scene.blocks) {
    if (!b.is_box()) {
      throw Error("tamp: block '" + b.name + "' is a " + scene::ShapeKindName(b.shape.kind) +
                  "; the grasp and placement streams handle boxes only");
    }
  }
  const double edge = scene.blocks.empty() ? 0.05 : scene.blocks[0].size_m.x();
  finger_m_ = edge / 2.0 + config.finger_margin_m;
  home_ = model.FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), finger_m_);
  motion_.validity_resolution_rad = config.motion_resolution_rad;
  motion_.max_validity_checks = config.motion_max_checks;

  world_ = std::make_unique<sim::World>(scene_, &model.tree);
  world_->SetRobotPositions(home_);
  checker_ = std::make_unique<motion::RobotCollisionChecker>(model, *world_, motion_, home_);
  planner_ = std::make_unique<motion::MotionPlanner>(*checker_, motion_);
  std::vector<std::string> all_blocks;
  for (const auto& b : scene_.blocks) all_blocks.push_back(b.name);
  static_filter_ = checker_->MakeFilter(all_blocks, {});
  cubes_filter_ = checker_->MakeFilter({}, {});
  for (const auto& held : scene_.blocks) {
    std::vector<std::string> others;
    for (const auto& b : scene_.blocks) {
      if (b.name != held.name) others.push_back(b.name);
    }
    held_filter_.push_back(checker_->MakeFilter(others, {}));
    held_only_.push_back(world_->MakeCollisionFilter(others, world_->robot_link_bodies(), {}));
  }

  // gripper shapes in the tool frame: the fingers, which reach below the obstacle height in a grasp,
  // and the hand above them (it meets only a cube standing on another)
  const std::vector<Eigen::Isometry3d> X_WL = model.tree.LinkPoses(home_);
  const Eigen::Isometry3d X_TW = X_WL[model.tool].inverse();
  int root = model.tool;
  const auto& links = model.tree.links();
  const auto& joints = model.tree.joints();
  while (links[root].parent_joint >= 0 && joints[links[root].parent_joint].kind == robot::Joint::Kind::kFixed) {
    root = joints[links[root].parent_joint].parent_link;
  }
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    for (int j : links[l].child_joints) stack.push_back(joints[j].child_link);
    for (const robot::Shape& s : links[l].collisions) {
      if (s.kind != robot::Shape::Kind::kBox) continue;
      const Eigen::Isometry3d X_TS = X_TW * X_WL[l] * s.X_LS;
      const auto [lo, hi] = BoxAabb(s.box_size_m, X_TS);
      // tool z points down in a grasp: the largest tool z is the lowest point
      const double bottom = edge / 2.0 + config.tcp_above_centre_m - hi.z();
      if (bottom < config.obstacle_height_m) {
        gripper_.push_back({X_TS, s.box_size_m});
      } else {
        hand_.push_back({X_TS, s.box_size_m});
      }
    }
  }

  for (size_t i = 0; i < scene_.blocks.size(); ++i) {
    Value b;
    b.kind = Value::Kind::kBlock;
    b.name = scene_.blocks[i].name;
    b.block = static_cast<int>(i);
    blocks_.push_back(Make(b));
    Value p;
    p.kind = Value::Kind::kPose;
    p.name = scene_.blocks[i].name;
    p.block = static_cast<int>(i);
    p.X = scene_.blocks[i].X_WB();
    poses_.push_back(Make(p));
  }
  Value r;
  r.kind = Value::Kind::kRegion;
  r.name = "plate";
  plate_ = Make(r);

  // the support test: the cubes beside a cube that does not stand on what is under it
  held_up_by_.resize(scene_.blocks.size());
  if (config_.support_test) {
    scene::SupportSettings support;
    support.margin_m = config_.support_margin_m;
    for (size_t i = 0; i < scene_.blocks.size(); ++i) {
      held_up_by_[i] = scene::HeldUpBy(scene_.blocks, static_cast<int>(i), support);
      if (held_up_by_[i].empty()) continue;
      std::string note = scene_.blocks[i].name + " does not stand on what is under it: held up by";
      for (int j : held_up_by_[i]) note += " " + scene_.blocks[j].name;
      notes_.push_back(note + ", which wait until it is picked");
    }
  }
}

bool BinPickingStreams::HoldsUp(int block, int other) const {
  const std::vector<int>& by = held_up_by_[other];
  return std::find(by.begin(), by.end(), block) != by.end();
}

BinPickingStreams::~BinPickingStreams() = default;

std::vector<ValuePtr> BinPickingStreams::PlacementsFor(int block) const {
  // plate slots on a grid, nearest to the robot first; block i takes slots i, i + n, i + 2n, ...
  const scene::Box& plate = scene_.plate;
  const double edge = scene_.blocks[block].size_m.x();
  const double px = config_.placement_pitch_m.x(), py = config_.placement_pitch_m.y();
  const int nx = std::max(1, static_cast<int>(std::floor((plate.size_m.x() - edge) / px + 1e-9)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor((plate.size_m.y() - edge) / py + 1e-9)) + 1);
  // footprints keep placement_margin_m inside the plate's edge (a cube released flush with the
  // edge can settle a few millimetres over it)
  const double hx = std::max(0.0, (plate.size_m.x() - edge) / 2.0 - config_.placement_margin_m);
  const double hy = std::max(0.0, (plate.size_m.y() - edge) / 2.0 - config_.placement_margin_m);
  std::vector<Eigen::Vector2d> slots;
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      slots.emplace_back(plate.p_WB.x() + std::clamp((ix - (nx - 1) / 2.0) * px, -hx, hx),
                         plate.p_WB.y() + std::clamp((iy - (ny - 1) / 2.0) * py, -hy, hy));
    }
  }
  std::stable_sort(slots.begin(), slots.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.squaredNorm() < b.squaredNorm();
  });
  const int n = static_cast<int>(scene_.blocks.size());
  std::vector<size_t> order;
  for (size_t s = block; s < slots.size(); s += n) order.push_back(s);
  if (config_.placement_all_slots) {
    for (size_t s = 0; s < slots.size(); ++s) {
      if (static_cast<int>(s % n) != block) order.push_back(s);
    }
  }
  std::vector<ValuePtr> out;
  const double z = plate.p_WB.z() + plate.size_m.z() / 2.0 + scene_.blocks[block].size_m.z() / 2.0 + config_.placement_drop_m;
  for (size_t s : order) {
    Value p;
    p.kind = Value::Kind::kPose;
    p.name = scene_.blocks[block].name;
    p.block = block;
    p.X = Eigen::Isometry3d::Identity();
    p.X.translation() = Eigen::Vector3d(slots[s].x(), slots[s].y(), z);
    out.push_back(Make(p));
  }
  return out;
}


std::vector<std::vector<ValuePtr>> BinPickingStreams::InverseKinematics(const Value& pose, const Value& grasp, int k,
                                                                        std::vector<Eigen::VectorXd>& earlier) {
  // the grasp sampler may have asked already (dominated grasps)
  if (k == 0) {
    auto cached = first_ik_.find({&pose, &grasp});
    if (cached != first_ik_.end()) {
      if (!cached->second.result.empty()) earlier.push_back(cached->second.q_above);
      return cached->second.result;
    }
  }
  // fingers (open and closing) against the walls first: cheap
  const bool pick = AtInitialPose(pose);
  const GraspFootprints f = FootprintsOf(pose.block, pose.X, grasp.X, grasp.peel_B_m, pick);
  for (const scene::Box& w : scene_.walls) {
    if (!Clears(f, w, false)) return {};
  }
  const Eigen::Isometry3d X_WT = pose.X * grasp.X.inverse();
  Eigen::Isometry3d X_WT_above = X_WT;
  X_WT_above.translation().z() += config_.approach_height_m;
  robot::IkOptions o;
  o.max_attempts = config_.ik_attempts;
  o.seed = config_.ik_seed;
  Eigen::VectorXd q_above;
  if (k == 0) {
    // the first solution: seeded at home, restarts as the ik seeds them
    const robot::IkResult r = ik_.Solve(X_WT_above, home_, o);
    if (!r.success) return {};
    q_above = r.q;
  } else {
    // another branch: single attempts from seeded random starts, the first distinct one kept
    std::mt19937_64 rng(config_.ik_seed * 1000003ull + static_cast<unsigned long long>(k));
    const Eigen::VectorXd lo = model_.tree.LowerLimits(), hi = model_.tree.UpperLimits();
    o.max_attempts = 1;
    for (int attempt = 0; attempt < config_.ik_attempts && q_above.size() == 0; ++attempt) {
      Eigen::VectorXd start = home_;
      for (int j : model_.arm) start[j] = lo[j] + (hi[j] - lo[j]) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      const robot::IkResult r = ik_.Solve(X_WT_above, start, o);
      if (!r.success) continue;
      bool distinct = true;
      for (const Eigen::VectorXd& e : earlier) {
        double d = 0;
        for (int j : model_.arm) d = std::max(d, std::abs(r.q[j] - e[j]));
        distinct &= d > config_.ik_distinct_rad;
      }
      if (distinct) q_above = r.q;
    }
    if (q_above.size() == 0) return {};
  }
  earlier.push_back(q_above);
  q_above[model_.finger] = finger_m_;
  // the straight lines of an approach and a lift: ik every cartesian_step_m, the arm against the walls,
  // the plate, the floor and itself
  auto straight = [&](const Eigen::VectorXd& q_from, const Eigen::Isometry3d& X_WT_to) {
    return motion::PlanCartesianLine(model_, ik_, q_from, X_WT_to, config_.cartesian_step_m, motion_.max_joint_jump_rad,
                                     checker_.get(), &static_filter_);
  };
  const motion::CartesianPath line = straight(q_above, X_WT);
  if (!line.success) return {};
  // a peeling grasp at a pick: the way up slides the cube along the floor first, lifts it straight
  // until its bottom is a centimetre above its top at the grasp (clear of the cubes beside it),
  // then goes on in a line to the approach configuration (the peel undone above the cubes)
  std::vector<Eigen::VectorXd> lift;
  const Eigen::Vector2d peel_W = PeelInWorld(pose.X, grasp.peel_B_m);
  if (pick && f.lift_rule && peel_W.norm() > 0.0) {
    Eigen::Isometry3d X_WT_peeled = X_WT;
    X_WT_peeled.translation().head<2>() += peel_W;
    const motion::CartesianPath slide = straight(line.q.back(), X_WT_peeled);
    if (!slide.success) return {};
    Eigen::Isometry3d X_WT_clear = X_WT_peeled;
    X_WT_clear.translation().z() += std::min(config_.approach_height_m, f.cube_top_z_m - f.cube_bottom_z_m + kPeelClearRise_m);
    const motion::CartesianPath rise = straight(slide.q.back(), X_WT_clear);
    if (!rise.success) return {};
    const motion::CartesianPath up = straight(rise.q.back(), X_WT_above);
    if (!up.success) return {};
    // it ends where the carry starts: the approach configuration itself
    const double last_jump_rad = (up.q.back() - q_above).cwiseAbs().maxCoeff();
    if (last_jump_rad > motion_.max_joint_jump_rad) return {};
    lift = slide.q;
    lift.insert(lift.end(), rise.q.begin() + 1, rise.q.end());
    lift.insert(lift.end(), up.q.begin() + 1, up.q.end());
    lift.front() = line.q.back();
    lift.back() = q_above;
  }
  Value q;
  q.kind = Value::Kind::kConf;
  q.q = q_above;
  Value t;
  t.kind = Value::Kind::kTraj;
  t.path = line.q;
  t.lift = std::move(lift);
  return {{Make(q), Make(t)}};
}

std::vector<std::vector<ValuePtr>> BinPickingStreams::PlanMotion(const Value* held_block, const Value* grasp,
                                                                 const ValuePtr& conf, MotionTry how) {
  motion::PlanResult r;
  const Eigen::VectorXd& q_to = conf->q;
  const bool direct_only = how == MotionTry::kStraight;
  // holding: where the arm alone is known to clear the segment, only the held cube is checked
  auto arm = arm_segment_clear_.find(conf);
  const bool arm_clear = held_block && arm != arm_segment_clear_.end() && arm->second;
  if (direct_only && held_block && arm != arm_segment_clear_.end() && !arm->second) return {};
  const int b = held_block ? held_block->block : -1;
  const sim::CollisionFilter& filter = !held_block ? static_filter_ : arm_clear ? held_only_[b] : held_filter_[b];
  auto plan = [&] {
    if (!direct_only) {
      // capped by the solve's deadline: a plan cut there ends the solve as TIMEOUT
      const double left = std::chrono::duration<double>(deadline_ - std::chrono::steady_clock::now()).count();
      planner_->set_time_limit_s(std::clamp(left, 1e-3, 1e6));
      const sim::CollisionFilter& f =
          how == MotionTry::kOmplAroundCubes ? cubes_filter_ : held_block ? held_filter_[b] : static_filter_;
      r = planner_->Plan(home_, q_to, f);
      // around the cubes: a straight segment is what the first try gave already
      if (how == MotionTry::kOmplAroundCubes && r.status == "direct") r.solved = false;
      return;
    }
    // the straight segment, sampled as RobotCollisionChecker::SegmentValid does (each sample once)
    const double length = (q_to - home_).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / motion_.validity_resolution_rad)));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::VectorXd q = home_ + (q_to - home_) * (static_cast<double>(i) / steps);
      if (!checker_->Valid(q, filter)) return;
    }
    r.solved = true;
    r.path = {home_, q_to};
  };
  if (held_block) {
    world_->SetRobotPositions(home_);
    world_->Attach(held_block->name, model_.tool_link, grasp->X);
    try {
      plan();
    } catch (...) {
      world_->Detach(held_block->name);
      throw;
    }
    world_->Detach(held_block->name);
  } else {
    plan();
  }
  // the arm's own verdict on the straight segment: an empty-hand check, or a holding one that held
  if (direct_only && (!held_block || r.solved)) arm_segment_clear_.emplace(conf, r.solved);
  if (!r.solved) return {};
  Value m;
  m.kind = Value::Kind::kTraj;
  m.path = r.path;
  if (held_block) {
    m.held = held_block->name;
    m.X = grasp->X;
  }
  return {{Make(m)}};
}

namespace {

// the motion tries of one instance, one per call: the straight segment; ompl with the cubes
// ignored where the straight segment failed; ompl around the cubes (if enabled). every call after
// the first is a costly fallback, deferred (Generator::deferred) until the planner needs it
class MotionTries : public Generator {
 public:
  using Fn = std::function<std::vector<std::vector<ValuePtr>>()>;
  MotionTries(Fn straight, Fn ompl, Fn around_cubes)
      : straight_(std::move(straight)), ompl_(std::move(ompl)), around_(std::move(around_cubes)) {}
  std::vector<std::vector<ValuePtr>> Next() override {
    Advance();
    std::vector<std::vector<ValuePtr>> out;
    switch (next_) {
      case 0: out = straight_(); break;
      case 1: out = ompl_(); break;
      case 2: out = around_(); break;
      default: return {};
    }
    found_ |= !out.empty();
    ++next_;
    Advance();
    return out;
  }
  bool exhausted() const override { return next_ > 2; }
  bool deferred() const override { return next_ > 0 && next_ <= 2; }

 private:
  // skip the tries that cannot add anything
  void Advance() {
    if (next_ == 1 && found_) ++next_;
    if (next_ == 2 && !around_) ++next_;
  }
  Fn straight_, ompl_, around_;
  int next_ = 0;
  bool found_ = false;
};

// the ik solutions of one (pose, grasp), one per call
class IkTries : public Generator {
 public:
  IkTries(std::function<std::vector<std::vector<ValuePtr>>(int, std::vector<Eigen::VectorXd>&)> fn, int count)
      : fn_(std::move(fn)), count_(count) {}
  std::vector<std::vector<ValuePtr>> Next() override {
    if (k_ >= count_) return {};
    return fn_(k_++, earlier_);
  }
  bool exhausted() const override { return k_ >= count_; }

 private:
  std::function<std::vector<std::vector<ValuePtr>>(int, std::vector<Eigen::VectorXd>&)> fn_;
  int count_, k_ = 0;
  std::vector<Eigen::VectorXd> earlier_;
};

}  // namespace

std::unique_ptr<Generator> BinPickingStreams::MotionGenerator(ValuePtr held_block, ValuePtr grasp, ValuePtr conf) {
  auto run = [=, this](MotionTry how) { return PlanMotion(held_block.get(), grasp.get(), conf, how); };
  MotionTries::Fn around;
  if (config_.motion_avoid_cubes) around = [run] { return run(MotionTry::kOmplAroundCubes); };
  return std::make_unique<MotionTries>([run] { return run(MotionTry::kStraight); },
                                       [run] { return run(MotionTry::kOmpl); }, std::move(around));
}

void BinPickingStreams::Sweep(const Value& traj) const {
  if (!traj.swept.empty() || traj.path.empty()) return;
  const auto& links = model_.tree.links();
  const Eigen::Vector3d edge = scene_.blocks.empty() ? Eigen::Vector3d::Constant(0.05) : scene_.blocks[0].size_m;
  auto add = [&](const Eigen::VectorXd& q) {
    const std::vector<Eigen::Isometry3d> X_WL = model_.tree.LinkPoses(q);
    for (size_t l = 0; l < links.size(); ++l) {
      if (static_cast<int>(l) == model_.base) continue;  // the base stands on the floor, far from the bin
      for (const robot::Shape& s : links[l].collisions) {
        const Eigen::Isometry3d X = X_WL[l] * s.X_LS;
        Eigen::Vector3d size = s.box_size_m;
        if (s.kind == robot::Shape::Kind::kCylinder) size = Eigen::Vector3d(2 * s.radius_m, 2 * s.radius_m, s.length_m);
        if (s.kind == robot::Shape::Kind::kSphere) size = Eigen::Vector3d::Constant(2 * s.radius_m);
        traj.swept.push_back(BoxAabb(size, X));
      }
    }
    if (!traj.held.empty()) traj.swept.push_back(BoxAabb(edge, X_WL[model_.tool] * traj.X));
  };
  for (size_t i = 0; i + 1 < traj.path.size(); ++i) {
    const double d = (traj.path[i + 1] - traj.path[i]).cwiseAbs().maxCoeff();
    const int n = std::max(1, static_cast<int>(std::ceil(d / config_.trajectory_check_resolution_rad)));
    for (int k = 0; k < n; ++k) add(traj.path[i] + (traj.path[i + 1] - traj.path[i]) * (static_cast<double>(k) / n));
  }
  add(traj.path.back());
}

bool BinPickingStreams::TrajectoryClears(const Value& traj, const Eigen::Isometry3d& X_WB) const {
  Sweep(traj);
  const Eigen::Vector3d edge = scene_.blocks.empty() ? Eigen::Vector3d::Constant(0.05) : scene_.blocks[0].size_m;
  auto [lo, hi] = BoxAabb(edge, X_WB);
  lo -= Eigen::Vector3d::Constant(config_.trajectory_margin_m);
  hi += Eigen::Vector3d::Constant(config_.trajectory_margin_m);
  for (const auto& [a, b] : traj.swept) {
    if ((a.array() <= hi.array()).all() && (lo.array() <= b.array()).all()) return false;
  }
  return true;
}

StreamRegistry BinPickingStreams::Registry() {
  StreamRegistry r;
  r["sample-pose"] = {[this](const std::vector<ValuePtr>& in) { return ListGenerator(
                          [&] {
                            std::vector<std::vector<ValuePtr>> items;
                            for (const ValuePtr& p : PlacementsFor(in[0]->block)) items.push_back({p});
                            return items;
                          }(),
                          1); },
                      1};
  r["sample-grasp"] = {[this](const std::vector<ValuePtr>& in) {
                         // each batch at once (their approach tests are eager: a blocked cube is
                         // known blocked after three calls)
                         return GraspGenerator(in[0]);
                       },
                       0};  // with the tests: a new grasp is tested before placements are sampled for it
  r["inverse-kinematics"] = {[this](const std::vector<ValuePtr>& in) -> std::unique_ptr<Generator> {
                               return std::make_unique<IkTries>(
                                   [this, in](int k, std::vector<Eigen::VectorXd>& earlier) {
                                     return InverseKinematics(*in[1], *in[2], k, earlier);
                                   },
                                   config_.ik_solutions);
                             },
                             2};
  // the straight joint-space segment first; ompl only when the planner finds nothing without it
  r["plan-free-motion"] = {[this](const std::vector<ValuePtr>& in) { return MotionGenerator(nullptr, nullptr, in[0]); },
                           3};
  // inputs (?b ?p ?g ?q ?t); the values outlive the generator (the solver keeps its objects)
  r["plan-holding-motion"] = {[this](const std::vector<ValuePtr>& in) {
                                return MotionGenerator(in[0], in[2], in[3]);
                              },
                              3};
  // inputs (?b ?p ?g ?b2 ?p2)
  r["test-cfree-approach"] = {[this](const std::vector<ValuePtr>& in) {
                                return TestGenerator([this, in] {
                                  if (in[0]->block == in[3]->block) return true;
                                  // the support test: a cube held up by the picked one falls when it goes
                                  if (AtInitialPose(*in[1]) && AtInitialPose(*in[4]) && HoldsUp(in[0]->block, in[3]->block)) {
                                    return false;
                                  }
                                  // one test for pick and place: the closing sweep at every pose
                                  // (on the plate the slots are far enough apart for it)
                                  auto f = approach_footprints_.find({in[1], in[2]});
                                  if (f == approach_footprints_.end()) {
                                    f = approach_footprints_.emplace(std::make_pair(in[1], in[2]),
                                                                     FootprintsOf(in[0]->block, in[1]->X, in[2]->X, in[2]->peel_B_m,
                                                                                  AtInitialPose(*in[1]))).first;
                                  }
                                  return Clears(f->second, BoxAt(scene_.blocks[in[3]->block].size_m, in[4]->X));
                                });
                              },
                              0};
  // inputs (?b ?p ?b2 ?p2)
  r["test-cfree-pose"] = {[this](const std::vector<ValuePtr>& in) {
                            return TestGenerator([this, in] {
                              if (in[0]->block == in[2]->block) return true;
                              const scene::Box a = BoxAt(scene_.blocks[in[0]->block].size_m, in[1]->X);
                              const scene::Box b = BoxAt(scene_.blocks[in[2]->block].size_m, in[3]->X);
                              return std::abs(a.p_WB.z() - b.p_WB.z()) > a.size_m.z() ||
                                     !scene::FootprintsOverlap(a, b, config_.finger_clearance_m);
                            });
                          },
                          0};
  // inputs (?m ?b2 ?p2)
  r["test-cfree-traj"] = {[this](const std::vector<ValuePtr>& in) {
                            return TestGenerator([this, in] {
                              if (!in[0]->held.empty() && in[0]->held == in[1]->name) return true;
                              return TrajectoryClears(*in[0], in[2]->X);
                            });
                          },
                          0};
  return r;
}

StreamProblem BinPickingStreams::Problem() const {
  StreamProblem p;
  p.objects.emplace_back("plate", plate_);
  std::vector<pddl::Condition> goals;
  p.init.push_back({"region", {"plate"}, {}});
  p.init.push_back({"handempty", {}, {}});
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const std::string b = blocks_[i]->name;
    const std::string pose = "pose_" + b;
    p.objects.emplace_back(b, blocks_[i]);
    p.objects.emplace_back(pose, poses_[i]);
    p.init.push_back({"block", {b}, {}});
    p.init.push_back({"pose", {b, pose}, {}});
    p.init.push_back({"atpose", {b, pose}, {}});
    if (scene::FootprintOnPlate(scene_.blocks[i], scene_.plate, 0.0)) p.init.push_back({"contain", {b, pose, "plate"}, {}});
    goals.push_back(pddl::Condition::MakeAtom("on", {b, "plate"}));
  }
  p.goal = pddl::Condition::And(std::move(goals));
  return p;
}

}  // namespace pushtamp::tamp
