// the bin-picking streams' grasps: the top grasps of a cube, their finger footprints and the
// closing sweep tested against an obstacle, and the grasp stream (bin_picking.h)
#include "engine/tamp/bin_picking.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <tuple>

#include "engine/scene/scene_generators.h"
#include "engine/sim/scene_census.h"

namespace pushtamp::tamp {

namespace {

// an obstacle whose top is at most this far above a grasped cube's bottom lies under it
constexpr double kUnderCubeTolerance_m = 0.001;

// the gap to a cube beside once the grasped cube is where its lift starts; two cubes that overlap
// at the grasp (an estimate from depth can make them: real cubes touch at most) count as touching,
// so a peel opens the gap by what it moves, not by what it undoes of the overlap (the footprints'
// signed distance: the gap, or minus the overlap's depth)
double SignedFootprintGap_m(const scene::Box& a, const scene::Box& b) {
  const double overlap_m = scene::FootprintPenetration_m(a, b);
  return overlap_m > 0.0 ? -overlap_m : scene::FootprintGap_m(a, b);
}
double LiftGap_m(const scene::Box& cube_at, const scene::Box& cube_lifted, const scene::Box& other) {
  return SignedFootprintGap_m(cube_lifted, other) + scene::FootprintPenetration_m(cube_at, other);
}

using internal::BoxAabb;
ValuePtr MakeGrasp(Value v) { return internal::MakeValue(std::move(v)); }

// the grasps of a cube: the four centred ones at the first call, the others (offsets, then hand
// yaws) in later deferred batches, listed only when the first of those is asked for (the
// dominance test asks ik, which a scene solved with centred grasps never pays for)
class GraspBatches : public Generator {
 public:
  using Rest = std::function<std::pair<std::vector<ValuePtr>, std::vector<size_t>>()>;
  GraspBatches(std::vector<ValuePtr> first, Rest rest, bool has_rest)
      : first_(std::move(first)), rest_fn_(std::move(rest)), has_rest_(has_rest) {}
  std::vector<std::vector<ValuePtr>> Next() override {
    std::vector<std::vector<ValuePtr>> out;
    if (calls_++ == 0) {
      for (const ValuePtr& g : first_) out.push_back({g});
      return out;
    }
    if (!listed_) {
      std::tie(rest_, ends_) = rest_fn_();
      ends_.push_back(rest_.size());
      listed_ = true;
    }
    if (exhausted()) return out;
    const size_t end = std::min(ends_[std::min(batch_++, ends_.size() - 1)], rest_.size());
    for (size_t i = next_; i < end; ++i) out.push_back({rest_[i]});
    next_ = std::max(next_, end);
    return out;
  }
  bool exhausted() const override {
    if (calls_ == 0) return false;
    if (!listed_) return !has_rest_;
    return next_ >= rest_.size();
  }
  // the later batches only where the planner finds no plan with the earlier ones
  bool deferred() const override { return calls_ > 0 && !exhausted(); }

 private:
  std::vector<ValuePtr> first_;
  Rest rest_fn_;
  bool has_rest_;
  std::vector<ValuePtr> rest_;
  std::vector<size_t> ends_;
  size_t calls_ = 0, batch_ = 0, next_ = 0;
  bool listed_ = false;
};


}  // namespace

std::vector<Eigen::Isometry3d> BinPickingStreams::TopGrasps() const {
  // centred grasps first (both face axes, both hand yaws), then each offset and yaw offset
  std::vector<Eigen::Isometry3d> out;
  for (double yaw : config_.grasp_yaw_offsets_rad) {
    for (double offset : config_.grasp_offsets_m) {
      for (int k = 0; k < 4; ++k) {
        Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
        X_BT.linear() = (Eigen::AngleAxisd(k * M_PI / 2.0 + yaw, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
        // the tool's x axis lies along the faces the fingers squeeze
        X_BT.translation() = Eigen::Vector3d(0, 0, config_.tcp_above_centre_m) + offset * X_BT.linear().col(0);
        out.push_back(X_BT.inverse());
      }
    }
  }
  return out;
}

std::vector<scene::Box> BinPickingStreams::FingerBoxes(const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB) const {
  std::vector<scene::Box> out;
  const Eigen::Isometry3d X_WT = X_WB * X_TB.inverse();
  for (const PadBox& g : gripper_) out.push_back(BoxAt(g.size_m, X_WT * g.X_TS, "finger"));
  return out;
}

Eigen::Vector2d BinPickingStreams::PeelInWorld(const Eigen::Isometry3d& X_WB, const Eigen::Vector2d& peel_B_m) {
  // along the floor: the cube's frame turned about z (a mildly tilted cube slides flat)
  const Eigen::Vector3d d_W = X_WB.linear() * Eigen::Vector3d(peel_B_m.x(), peel_B_m.y(), 0.0);
  const Eigen::Vector2d flat = d_W.head<2>();
  return flat.norm() > 0.0 ? Eigen::Vector2d(flat.normalized() * peel_B_m.norm()) : Eigen::Vector2d::Zero();
}

bool BinPickingStreams::AtInitialPose(const Value& pose) const {
  return pose.block >= 0 && pose.block < static_cast<int>(poses_.size()) && poses_[pose.block].get() == &pose;
}

std::vector<scene::Box> BinPickingStreams::HandBoxes(const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB) const {
  std::vector<scene::Box> out;
  const Eigen::Isometry3d X_WT = X_WB * X_TB.inverse();
  for (const PadBox& g : hand_) out.push_back(BoxAt(g.size_m, X_WT * g.X_TS, "hand"));
  return out;
}

BinPickingStreams::GraspFootprints BinPickingStreams::FootprintsOf(int block, const Eigen::Isometry3d& X_WB,
                                                                    const Eigen::Isometry3d& X_TB,
                                                                    const Eigen::Vector2d& peel_B_m, bool pick) const {
  GraspFootprints f{FingerBoxes(X_WB, X_TB), GraspSweep(scene_.blocks[block].size_m, X_WB, X_TB, gripper_), 0.0, 0.0, 0.0,
                    HandBoxes(X_WB, X_TB), 0.0, false, scene::Box{}, scene::Box{}, {}, {}};
  f.hand_bottom_z_m = std::numeric_limits<double>::infinity();
  for (const scene::Box& h : f.hand) f.hand_bottom_z_m = std::min(f.hand_bottom_z_m, BoxAabb(h.size_m, h.X_WB()).first.z());
  f.fingers_bottom_z_m = std::numeric_limits<double>::infinity();
  for (const scene::Box& finger : f.fingers) f.fingers_bottom_z_m = std::min(f.fingers_bottom_z_m, BoxAabb(finger.size_m, finger.X_WB()).first.z());
  const auto [cube_lo, cube_hi] = BoxAabb(scene_.blocks[block].size_m, X_WB);
  f.cube_bottom_z_m = cube_lo.z();
  f.cube_top_z_m = cube_hi.z();
  f.lift_rule = pick && config_.lift_press_gap_m > 0.0;
  if (f.lift_rule) {
    Eigen::Isometry3d X_WB_lifted = X_WB;
    const Eigen::Vector2d peel_W = PeelInWorld(X_WB, peel_B_m);
    X_WB_lifted.translation().head<2>() += peel_W;
    f.cube_at = BoxAt(scene_.blocks[block].size_m, X_WB, scene_.blocks[block].name);
    f.cube_lifted = BoxAt(scene_.blocks[block].size_m, X_WB_lifted, scene_.blocks[block].name);
    if (peel_W.norm() > 0.0) {
      f.fingers_peeled = FingerBoxes(X_WB_lifted, X_TB);
      f.hand_peeled = HandBoxes(X_WB_lifted, X_TB);
    }
  }
  return f;
}

bool BinPickingStreams::Clears(const GraspFootprints& f, const scene::Box& obstacle, bool obstacle_is_cube) const {
  // the footprints are compared in the floor plane; an obstacle wholly below the fingers (a cube
  // under the one grasped) cannot meet them, and one under the grasped cube is not swept by its turn
  const auto [obstacle_lo, obstacle_hi] = BoxAabb(obstacle.size_m, obstacle.X_WB());
  const double obstacle_top_z = obstacle_hi.z();
  if (obstacle_top_z + config_.finger_clearance_m > f.fingers_bottom_z_m) {
    for (const scene::Box& finger : f.fingers) {
      if (scene::FootprintsOverlap(finger, obstacle, config_.finger_clearance_m)) return false;
    }
    // the fingers where the peel takes them
    for (const scene::Box& finger : f.fingers_peeled) {
      if (scene::FootprintsOverlap(finger, obstacle, config_.finger_clearance_m)) return false;
    }
  }
  // the hand above the fingers against a cube standing on another (the arm's collision checks
  // leave the cubes out; walls are theirs)
  if (obstacle_is_cube && obstacle_top_z + config_.finger_clearance_m > f.hand_bottom_z_m) {
    for (const std::vector<scene::Box>* boxes : {&f.hand, &f.hand_peeled}) {
      for (const scene::Box& h : *boxes) {
        if (scene::FootprintsOverlap(h, obstacle, config_.finger_clearance_m)) return false;
      }
    }
  }
  if (obstacle_top_z + config_.grasp_sweep_clearance_m > f.fingers_bottom_z_m &&
      !f.sweep.PadsClear(obstacle, config_.grasp_sweep_clearance_m)) {
    return false;
  }
  // the lift rule: a cube beside the grasped one (not under, not on it) keeps lift_press_gap_m
  // from it where the lift starts; a wall only has to clear a peel (the cube slides, not the wall)
  if (f.lift_rule && obstacle_top_z > f.cube_bottom_z_m + kUnderCubeTolerance_m &&
      obstacle_lo.z() < f.cube_top_z_m - kUnderCubeTolerance_m && (obstacle_is_cube || !f.fingers_peeled.empty()) &&
      LiftGap_m(f.cube_at, f.cube_lifted, obstacle) < config_.lift_press_gap_m) {
    return false;
  }
  return obstacle_top_z <= f.cube_bottom_z_m + kUnderCubeTolerance_m || f.sweep.TurnClears(obstacle, config_.grasp_sweep_clearance_m);
}

std::vector<Eigen::Vector2d> BinPickingStreams::PeelsOf(int block) const {
  const std::vector<Eigen::Vector2d> none{Eigen::Vector2d::Zero()};
  if (config_.lift_press_gap_m <= 0.0 || config_.peel_distance_m <= 0.0) return none;
  const Eigen::Isometry3d& X_WB = poses_[block]->X;
  const scene::Box cube = BoxAt(scene_.blocks[block].size_m, X_WB);
  const auto [cube_lo, cube_hi] = BoxAabb(cube.size_m, X_WB);
  auto beside = [&](const scene::Box& o) {
    const auto [lo, hi] = BoxAabb(o.size_m, o.X_WB());
    return hi.z() > cube_lo.z() + kUnderCubeTolerance_m && lo.z() < cube_hi.z() - kUnderCubeTolerance_m;
  };
  std::vector<scene::Box> others, pressed;
  std::vector<bool> is_pressed;  // per entry of others
  for (size_t j = 0; j < scene_.blocks.size(); ++j) {
    if (static_cast<int>(j) == block) continue;
    const scene::Box o = BoxAt(scene_.blocks[j].size_m, poses_[j]->X);
    if (!beside(o)) continue;
    others.push_back(o);
    is_pressed.push_back(scene::FootprintGap_m(cube, o) < config_.lift_press_gap_m);
    if (is_pressed.back()) pressed.push_back(o);
  }
  if (pressed.empty()) return none;
  // the eight directions of the cube's faces and corners: which pressed cubes each frees, and how
  // close it comes to anything beside (a wall it would meet rules it out)
  struct Candidate {
    Eigen::Vector2d peel_B_m;
    uint64_t frees = 0;
    int count = 0;
    double opened_m = 0.0;   // the smallest gap it opens to a pressed cube it frees
    double closest_m = 0.0;  // to the cubes beside that were not pressed
  };
  std::vector<Candidate> candidates;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4.0;
    Candidate c{config_.peel_distance_m * Eigen::Vector2d(std::cos(a), std::sin(a))};
    Eigen::Isometry3d X_WB_moved = X_WB;
    X_WB_moved.translation().head<2>() += PeelInWorld(X_WB, c.peel_B_m);
    const scene::Box moved = BoxAt(cube.size_m, X_WB_moved);
    bool walled = false;
    for (const scene::Box& w : scene_.walls) walled |= beside(w) && scene::FootprintGap_m(moved, w) < config_.lift_press_gap_m;
    if (walled) continue;
    c.opened_m = c.closest_m = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < pressed.size() && i < 64; ++i) {
      const double gap_m = LiftGap_m(cube, moved, pressed[i]);
      if (gap_m >= config_.lift_press_gap_m) {
        c.frees |= uint64_t{1} << i;
        ++c.count;
        c.opened_m = std::min(c.opened_m, gap_m);
      }
    }
    for (size_t i = 0; i < others.size(); ++i) {
      if (!is_pressed[i]) c.closest_m = std::min(c.closest_m, LiftGap_m(cube, moved, others[i]));
    }
    if (c.count > 0) candidates.push_back(c);
  }
  if (candidates.empty()) return none;
  // the most pressed cubes freed, then the widest gap opened to them, then the most room kept
  auto better = [](const Candidate& x, const Candidate& y) {
    if (x.count != y.count) return x.count > y.count;
    if (std::abs(x.opened_m - y.opened_m) > 1e-9) return x.opened_m > y.opened_m;
    return x.closest_m > y.closest_m + 1e-9;
  };
  const Candidate* first = &candidates.front();
  for (const Candidate& c : candidates) {
    if (better(c, *first)) first = &c;
  }
  std::vector<Eigen::Vector2d> out{first->peel_B_m};
  const Candidate* second = nullptr;
  for (const Candidate& c : candidates) {
    if ((c.frees & ~first->frees) == 0) continue;
    if (!second || better(c, *second)) second = &c;
  }
  if (second) out.push_back(second->peel_B_m);
  return out;
}

bool BinPickingStreams::GraspClears(int block, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB,
                                    const scene::Box& obstacle) const {
  return Clears(FootprintsOf(block, X_WB, X_TB), obstacle);
}

bool BinPickingStreams::PadsOnFace(int block, const Eigen::Isometry3d& X_TB) const {
  return GraspPadOverlapM(scene_.blocks[block].size_m, X_TB, gripper_) >= config_.min_pad_overlap_m;
}

std::unique_ptr<Generator> BinPickingStreams::GraspGenerator(const ValuePtr& block) {
  const int b = block->block;
  const std::vector<Eigen::Isometry3d> X_TB_all = TopGrasps();
  auto grasp = [this, block, b](const Eigen::Isometry3d& X_TB, const Eigen::Vector2d& peel_B_m) {
    Value g;
    g.kind = Value::Kind::kGrasp;
    g.name = block->name;
    g.block = b;
    g.X = X_TB;
    g.finger_m = finger_m_;
    g.peel_B_m = peel_B_m;
    return MakeGrasp(g);
  };
  // a cube tilted beyond what the pads close on gets no grasp
  const double tilt_rad = sim::TiltFromFlat_rad(BoxAt(scene_.blocks[b].size_m, poses_[b]->X, block->name));
  if (tilt_rad > config_.max_grasp_tilt_rad) {
    char line[200];
    std::snprintf(line, sizeof line, "%s is tilted %.2f rad from lying flat, beyond the %.2f rad the pads close on (max_grasp_tilt_rad): no grasp",
                  block->name.c_str(), tilt_rad, config_.max_grasp_tilt_rad);
    if (std::find(notes_.begin(), notes_.end(), line) == notes_.end()) notes_.push_back(line);
    return ListGenerator({});
  }
  // each grasp once per peel the cube may take (one, none, where no cube presses on it)
  const std::vector<Eigen::Vector2d> peels = PeelsOf(b);
  const int n_peels = static_cast<int>(peels.size());
  // the four centred grasps (their hand turns k), less those with too little pad on the face
  const size_t n_first = std::min<size_t>(4, X_TB_all.size());
  std::vector<ValuePtr> first;
  std::vector<int> first_turn;
  for (size_t i = 0; i < n_first; ++i) {
    if (!PadsOnFace(b, X_TB_all[i])) continue;
    for (int pi = 0; pi < n_peels; ++pi) {
      first.push_back(grasp(X_TB_all[i], peels[pi]));
      first_turn.push_back(static_cast<int>(i) + 4 * pi);
    }
  }
  auto rest = [this, b, X_TB_all, n_first, first, first_turn, grasp, peels, n_peels] {
    const size_t per_yaw = 4 * config_.grasp_offsets_m.size();
    const size_t n_blocks = scene_.blocks.size();
    const bool prune = config_.grasp_prune_dominated && n_blocks <= 64;
    const Eigen::Isometry3d& X_WB = poses_[b]->X;
    // the cubes (bits) whose initial footprints a grasp's fingers meet at this cube's initial
    // pose (the approach test's verdict there), and whether they meet a wall (the ik's)
    auto blockers = [&](const Eigen::Isometry3d& X_TB, const Eigen::Vector2d& peel_B_m, bool& wall) {
      uint64_t bits = 0;
      wall = false;
      const GraspFootprints f = FootprintsOf(b, X_WB, X_TB, peel_B_m, true);
      for (const scene::Box& w : scene_.walls) wall |= !Clears(f, w, false);
      for (size_t j = 0; j < n_blocks; ++j) {
        if (static_cast<int>(j) == b) continue;
        if (!Clears(f, BoxAt(scene_.blocks[j].size_m, poses_[j]->X))) bits |= uint64_t{1} << j;
      }
      return bits;
    };
    struct Kept {
      ValuePtr grasp;
      int turn;
      uint64_t bits;
      std::optional<bool> reachable;  // ik at the initial pose, asked only when it would dominate
    };
    std::vector<Kept> kept;
    bool wall = false;
    for (size_t i = 0; i < first.size() && prune; ++i) {
      kept.push_back({first[i], first_turn[i], blockers(first[i]->X, first[i]->peel_B_m, wall), std::nullopt});
    }
    std::vector<ValuePtr> out;
    std::vector<size_t> ends;
    for (size_t i = n_first; i < X_TB_all.size(); ++i) {
      if (i == per_yaw && i > n_first) ends.push_back(out.size());
      if (!PadsOnFace(b, X_TB_all[i])) continue;
      for (int pi = 0; pi < n_peels; ++pi) {
        if (!prune) {
          out.push_back(grasp(X_TB_all[i], peels[pi]));
          continue;
        }
        // a grasp is compared with the earlier ones of its hand turn and peel
        const int turn = static_cast<int>(i % 4) + 4 * pi;
        const uint64_t bits = blockers(X_TB_all[i], peels[pi], wall);
        // a wall in the way at the initial pose: the cube can never be picked with it
        if (wall) continue;
        // dominated: an earlier grasp of the same hand turn reaches the cube and meets only cubes this one meets
        bool dominated = false;
        for (Kept& k : kept) {
          if (k.turn != turn || (k.bits & ~bits) != 0) continue;
          if (!k.reachable) {
            std::vector<Eigen::VectorXd> earlier;
            FirstIk ik;
            ik.result = InverseKinematics(*poses_[b], *k.grasp, 0, earlier);
            if (!earlier.empty()) ik.q_above = earlier.front();
            k.reachable = !ik.result.empty();
            first_ik_[{poses_[b].get(), k.grasp.get()}] = std::move(ik);
          }
          if (*k.reachable) {
            dominated = true;
            break;
          }
        }
        if (dominated) continue;
        kept.push_back({grasp(X_TB_all[i], peels[pi]), turn, bits, std::nullopt});
        out.push_back(kept.back().grasp);
      }
    }
    return std::make_pair(std::move(out), std::move(ends));
  };
  return std::make_unique<GraspBatches>(std::move(first), std::move(rest), X_TB_all.size() > n_first);
}

}  // namespace pushtamp::tamp
