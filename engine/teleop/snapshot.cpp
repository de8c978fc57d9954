#include "engine/teleop/snapshot.h"

#include <algorithm>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::teleop {

namespace {

using nlohmann::json;

json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return {{"p_m", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

Eigen::Isometry3d PoseFromJson(const JsonReader& r) {
  const Eigen::VectorXd p = r.Numbers("p_m", 3);
  const Eigen::VectorXd q = r.Numbers("q_wxyz", 4);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

}  // namespace

json ToJson(const Snapshot& s) {
  json q = json::array();
  for (int i = 0; i < s.q.size(); ++i) q.push_back(s.q[i]);
  json held = nullptr;
  if (s.held) held = {{"block", s.held->block}, {"X_TB", PoseJson(s.held->X_TB)}};
  return {{"scene", scene::ToJson(s.scene)}, {"q_rad", q}, {"held", held}, {"time_s", s.time_s}};
}

Snapshot SnapshotFromJson(const json& j, const std::string& source) {
  const JsonReader r(j, "", source);
  Snapshot s;
  try {
    s.scene = scene::FromJson(r.Get("scene"), source, /*check_placement=*/false);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (in field 'scene')");
  }
  const json& q = r.Get("q_rad");
  if (!q.is_array() || q.empty()) throw FieldError(source, "q_rad", "expected a non-empty array of numbers");
  s.q = r.Numbers("q_rad", static_cast<int>(q.size()));
  const json& held = r.Get("held");
  if (!held.is_null()) {
    const JsonReader h = r.Object("held");
    s.held = Held{h.String("block"), PoseFromJson(h.Object("X_TB"))};
    if (!s.scene.FindBlock(s.held->block)) {
      throw FieldError(source, "held.block", "no block named '" + s.held->block + "' in the scene");
    }
  }
  s.time_s = r.NonNegative("time_s");
  return s;
}

bool SnapshotDifference::Within(double position_tol_m, double rotation_tol_rad, double joint_tol_rad) const {
  return same_bodies && same_held && position_m <= position_tol_m && rotation_rad <= rotation_tol_rad &&
         joint_rad <= joint_tol_rad;
}

SnapshotDifference Compare(const Snapshot& a, const Snapshot& b) {
  SnapshotDifference d;
  double worst = -1.0;
  auto boxes = [&](const std::vector<scene::Box>& x, const std::vector<scene::Box>& y) {
    if (x.size() != y.size()) {
      d.same_bodies = false;
      return;
    }
    for (size_t i = 0; i < x.size(); ++i) {
      if (x[i].name != y[i].name) d.same_bodies = false;
      const double dp = (x[i].p_WB - y[i].p_WB).norm();
      const double dr = x[i].q_WB.angularDistance(y[i].q_WB);
      d.position_m = std::max(d.position_m, dp);
      d.rotation_rad = std::max(d.rotation_rad, dr);
      if (dp + dr > worst) {
        worst = dp + dr;
        d.worst = x[i].name;
      }
    }
  };
  boxes(a.scene.blocks, b.scene.blocks);
  boxes(a.scene.walls, b.scene.walls);
  if (a.q.size() != b.q.size()) {
    d.same_bodies = false;
  } else if (a.q.size() > 0) {
    Eigen::Index i = 0;
    d.joint_rad = (a.q - b.q).cwiseAbs().maxCoeff(&i);
    if (d.joint_rad > worst) d.worst = "q[" + std::to_string(i) + "]";
  }
  d.same_held = a.held.has_value() == b.held.has_value() && (!a.held || a.held->block == b.held->block);
  return d;
}

}  // namespace pushtamp::teleop
