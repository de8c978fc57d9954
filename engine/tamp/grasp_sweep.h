#pragma once

// what a top grasp's closing fingers do to the cube, as footprints in the xy plane: a hand turned
// by an angle from the cube's faces turns the cube into line with the pads (about its centre,
// roughly), so its corners sweep the union of its footprints over the turn; the pads sweep from
// the open width in to the faces. and how much of each pad lies on the squeezed face.
// footprints are those of scene::FootprintsOverlap: boxes standing upright (the cube turns about
// its own z axis, the vertical for the cubes the solver accepts).
#include <vector>

#include <Eigen/Geometry>

#include "engine/scene/scene.h"

namespace pushtamp::tamp {

// a finger pad of the gripper model in the tool frame, at the open width
struct PadBox {
  Eigen::Isometry3d X_TS;
  Eigen::Vector3d size_m;
};

// the listed turns of the cube lie this close to each other along its corners' arcs: the swept
// region is within this of the listed footprints, and the clearance test adds it
inline constexpr double kGraspSweepStepM = 1e-4;

// the turn about the cube's z that brings its faces in line with the hand's (tool x along a face
// axis): the angle of the tool's x axis in the cube frame, to the nearest multiple of 90 deg,
// in [-pi/4, pi/4]
double GraspTurnRad(const Eigen::Isometry3d& X_TB);

// the footprints a grasp X_TB of a cube (size_m) at X_WB sweeps while the fingers close: each
// pad's box stretched along the closing axis from the open width to the face it stops on, then
// the cube turned by every listed angle in [0, turn] (none when the hand is square to it: the
// cube does not move). made once, tested against many obstacles
class GraspSweep {
 public:
  GraspSweep(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB,
             const std::vector<PadBox>& pads);
  // true if no footprint comes within clearance_m (+ kGraspSweepStepM) of the obstacle's; the
  // turned cube is listed only where the square around the disc its corners stay in reaches it
  bool Clears(const scene::Box& obstacle, double clearance_m) const;
  // the same, of the pads alone and of the turned cube alone
  bool PadsClear(const scene::Box& obstacle, double clearance_m) const;
  bool TurnClears(const scene::Box& obstacle, double clearance_m) const;
  // the pads' boxes, then the turned cube
  std::vector<scene::Box> Footprints() const;

 private:
  const std::vector<scene::Box>& Turns() const;
  Eigen::Vector3d size_m_;
  Eigen::Isometry3d X_WB_;
  double turn_rad_ = 0.0;
  int steps_ = -1;  // -1: square to the cube, nothing turns
  std::vector<scene::Box> pads_;
  scene::Box disc_;
  mutable std::vector<scene::Box> turns_;  // listed on first use
};

// one-off forms of the above
inline std::vector<scene::Box> GraspSweptFootprints(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB,
                                                    const Eigen::Isometry3d& X_TB, const std::vector<PadBox>& pads) {
  return GraspSweep(size_m, X_WB, X_TB, pads).Footprints();
}

inline bool GraspSweepClears(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB,
                             const std::vector<PadBox>& pads, const scene::Box& obstacle, double clearance_m) {
  return GraspSweep(size_m, X_WB, X_TB, pads).Clears(obstacle, clearance_m);
}

// the length of the squeezed face under the pad, along the face, once the cube is in line with
// the hand: the smallest over the pads (0 when a pad misses the face; infinite without pads)
double GraspPadOverlapM(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_TB, const std::vector<PadBox>& pads);

}  // namespace pushtamp::tamp
