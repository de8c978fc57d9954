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

BinPickingStreams::GraspFootprints BinPickingStreams::FootprintsOf(int block, const Eigen::Isometry3d& X_WB,
                                                                    const Eigen::Isometry3d& X_TB) const {
  GraspFootprints f{FingerBoxes(X_WB, X_TB), GraspSweep(scene_.blocks[block].size_m, X_WB, X_TB, gripper_)};
  f.fingers_bottom_z_m = std::numeric_limits<double>::infinity();
  for (const scene::Box& finger : f.fingers) f.fingers_bottom_z_m = std::min(f.fingers_bottom_z_m, BoxAabb(finger.size_m, finger.X_WB()).first.z());
  f.cube_bottom_z_m = BoxAabb(scene_.blocks[block].size_m, X_WB).first.z();
  return f;
}

bool BinPickingStreams::Clears(const GraspFootprints& f, const scene::Box& obstacle) const {
  // the footprints are compared in the floor plane; an obstacle wholly below the fingers (a cube
  // under the one grasped) cannot meet them, and one under the grasped cube is not swept by its turn
  const double obstacle_top_z = BoxAabb(obstacle.size_m, obstacle.X_WB()).second.z();
  if (obstacle_top_z + config_.finger_clearance_m > f.fingers_bottom_z_m) {
    for (const scene::Box& finger : f.fingers) {
      if (scene::FootprintsOverlap(finger, obstacle, config_.finger_clearance_m)) return false;
    }
  }
  if (obstacle_top_z + config_.grasp_sweep_clearance_m > f.fingers_bottom_z_m &&
      !f.sweep.PadsClear(obstacle, config_.grasp_sweep_clearance_m)) {
    return false;
  }
  return obstacle_top_z <= f.cube_bottom_z_m + kUnderCubeTolerance_m || f.sweep.TurnClears(obstacle, config_.grasp_sweep_clearance_m);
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
  auto grasp = [this, block, b](const Eigen::Isometry3d& X_TB) {
    Value g;
    g.kind = Value::Kind::kGrasp;
    g.name = block->name;
    g.block = b;
    g.X = X_TB;
    g.finger_m = finger_m_;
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
  // the four centred grasps (their hand turns k), less those with too little pad on the face
  const size_t n_first = std::min<size_t>(4, X_TB_all.size());
  std::vector<ValuePtr> first;
  std::vector<int> first_turn;
  for (size_t i = 0; i < n_first; ++i) {
    if (!PadsOnFace(b, X_TB_all[i])) continue;
    first.push_back(grasp(X_TB_all[i]));
    first_turn.push_back(static_cast<int>(i));
  }
  auto rest = [this, b, X_TB_all, n_first, first, first_turn, grasp] {
    const size_t per_yaw = 4 * config_.grasp_offsets_m.size();
    const size_t n_blocks = scene_.blocks.size();
    const bool prune = config_.grasp_prune_dominated && n_blocks <= 64;
    const Eigen::Isometry3d& X_WB = poses_[b]->X;
    // the cubes (bits) whose initial footprints a grasp's fingers meet at this cube's initial
    // pose (the approach test's verdict there), and whether they meet a wall (the ik's)
    auto blockers = [&](const Eigen::Isometry3d& X_TB, bool& wall) {
      uint64_t bits = 0;
      wall = false;
      const GraspFootprints f = FootprintsOf(b, X_WB, X_TB);
      for (const scene::Box& w : scene_.walls) wall |= !Clears(f, w);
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
    for (size_t i = 0; i < first.size() && prune; ++i) kept.push_back({first[i], first_turn[i], blockers(first[i]->X, wall), std::nullopt});
    std::vector<ValuePtr> out;
    std::vector<size_t> ends;
    for (size_t i = n_first; i < X_TB_all.size(); ++i) {
      if (i == per_yaw && i > n_first) ends.push_back(out.size());
      if (!PadsOnFace(b, X_TB_all[i])) continue;
      if (!prune) {
        out.push_back(grasp(X_TB_all[i]));
        continue;
      }
      const int turn = static_cast<int>(i % 4);
      const uint64_t bits = blockers(X_TB_all[i], wall);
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
      kept.push_back({grasp(X_TB_all[i]), turn, bits, std::nullopt});
      out.push_back(kept.back().grasp);
    }
    return std::make_pair(std::move(out), std::move(ends));
  };
  return std::make_unique<GraspBatches>(std::move(first), std::move(rest), X_TB_all.size() > n_first);
}

}  // namespace pushtamp::tamp
