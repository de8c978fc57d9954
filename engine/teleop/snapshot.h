#pragma once

// a teleop session's state as json: the scene, the robot's configuration and the held block
// (recorded in demo bags, engine/record). no world here: tests/fuzz/fuzz_recording.cpp compiles
// this file alone.
#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "engine/scene/scene.h"

namespace pushtamp::teleop {

// the block held in the hand (between the pads): its pose in the tool frame
struct Held {
  std::string block;
  Eigen::Isometry3d X_TB = Eigen::Isometry3d::Identity();
};

// everything the next call depends on: the scene (block and wall poses as simulated), the robot's
// full configuration and the held block. a world rebuilt from a snapshot (Teleop(model, snapshot))
// behaves like a fresh world: bodies at rest, the motors holding q, a held block squeezed by the
// fingers at their opening in q (held by friction, not attached).
struct Snapshot {
  scene::Scene scene;
  Eigen::VectorXd q;  // the tree's full position vector as measured (the finger joint included)
  std::optional<Held> held;
  double time_s = 0.0;  // simulated time since the teleop session began
};
nlohmann::json ToJson(const Snapshot& snapshot);
// errors name `source` and the field; the scene is read as scene::FromJson reads it
Snapshot SnapshotFromJson(const nlohmann::json& json, const std::string& source);

// how far two snapshots differ: the largest block / wall position and rotation differences, the
// largest joint difference, and whether the held block is the same
struct SnapshotDifference {
  double position_m = 0.0, rotation_rad = 0.0, joint_rad = 0.0;
  bool same_bodies = true;  // the same block and wall names in the same order
  bool same_held = true;
  std::string worst;        // the body or joint with the largest difference
  bool Within(double position_tol_m, double rotation_tol_rad, double joint_tol_rad) const;
};
SnapshotDifference Compare(const Snapshot& a, const Snapshot& b);

}  // namespace pushtamp::teleop
