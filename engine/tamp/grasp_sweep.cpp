#include "engine/tamp/grasp_sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/scene/scene_generators.h"

namespace pushtamp::tamp {

namespace {

// tool-frame aabb of a box of size s at X_TS
void GraspSweepAabb(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  const Eigen::Vector3d h = X.linear().cwiseAbs() * (size_m / 2.0);
  lo = X.translation() - h;
  hi = X.translation() + h;
}

// the cube in the tool frame once it is in line with the hand (turned about its own z)
Eigen::Isometry3d GraspAlignedX_TB(const Eigen::Isometry3d& X_TB) {
  return X_TB * Eigen::AngleAxisd(GraspTurnRad(X_TB), Eigen::Vector3d::UnitZ());
}

scene::Box GraspSweepBox(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB) {
  scene::Box b;
  b.name = "grasp_sweep";
  b.size_m = size_m;
  b.set_X_WB(X_WB);
  return b;
}

// each pad from the open width to the face it stops on, as world boxes (tool-axis aligned: a pad
// turned in the tool frame is covered by its tool-frame aabb)
std::vector<scene::Box> GraspPadSweeps(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB,
                                       const Eigen::Isometry3d& X_TB, const std::vector<PadBox>& pads) {
  Eigen::Vector3d cube_lo, cube_hi;
  GraspSweepAabb(size_m, GraspAlignedX_TB(X_TB), cube_lo, cube_hi);
  const Eigen::Isometry3d X_WT = X_WB * X_TB.inverse();
  std::vector<scene::Box> out;
  for (const PadBox& p : pads) {
    Eigen::Vector3d lo, hi;
    GraspSweepAabb(p.size_m, p.X_TS, lo, hi);
    // the fingers close along the tool's y axis
    if (lo.y() + hi.y() > cube_lo.y() + cube_hi.y()) {
      lo.y() = std::min(lo.y(), cube_hi.y());
    } else {
      hi.y() = std::max(hi.y(), cube_lo.y());
    }
    Eigen::Isometry3d X_TS = Eigen::Isometry3d::Identity();
    X_TS.translation() = (lo + hi) / 2.0;
    out.push_back(GraspSweepBox(hi - lo, X_WT * X_TS));
  }
  return out;
}

// the listed turns 0, turn / n, ..., turn: a corner's arc between neighbours is at most
// 2 * kGraspSweepStepM long, so each point of the swept region is within kGraspSweepStepM of one
// (-1: a hand square to the cube, to rounding, turns nothing)
int GraspTurnSteps(const Eigen::Vector3d& size_m, double turn_rad) {
  if (std::abs(turn_rad) < 1e-9) return -1;
  const double corner_m = size_m.head<2>().norm() / 2.0;
  return std::max(1, static_cast<int>(std::ceil(corner_m * std::abs(turn_rad) / (2.0 * kGraspSweepStepM))));
}

scene::Box GraspTurnedCube(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB, double turn_rad) {
  return GraspSweepBox(size_m, X_WB * Eigen::AngleAxisd(turn_rad, Eigen::Vector3d::UnitZ()));
}

}  // namespace

double GraspTurnRad(const Eigen::Isometry3d& X_TB) {
  const Eigen::Vector3d x_B = X_TB.inverse().linear().col(0);
  return std::remainder(std::atan2(x_B.y(), x_B.x()), M_PI / 2.0);
}

GraspSweep::GraspSweep(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB,
                       const std::vector<PadBox>& pads)
    : size_m_(size_m), X_WB_(X_WB), turn_rad_(GraspTurnRad(X_TB)), steps_(GraspTurnSteps(size_m, turn_rad_)),
      pads_(GraspPadSweeps(size_m, X_WB, X_TB, pads)) {
  // every turn of the cube lies in the square around the disc its corners stay in
  const double corner_m = size_m.head<2>().norm() / 2.0;
  disc_ = GraspSweepBox(Eigen::Vector3d(2.0 * corner_m, 2.0 * corner_m, size_m.z()), X_WB);
}

const std::vector<scene::Box>& GraspSweep::Turns() const {
  if (turns_.empty()) {
    for (int i = 0; i <= steps_; ++i) turns_.push_back(GraspTurnedCube(size_m_, X_WB_, turn_rad_ * i / steps_));
  }
  return turns_;
}

std::vector<scene::Box> GraspSweep::Footprints() const {
  std::vector<scene::Box> out = pads_;
  out.insert(out.end(), Turns().begin(), Turns().end());
  return out;
}

bool GraspSweep::Clears(const scene::Box& obstacle, double clearance_m) const {
  return PadsClear(obstacle, clearance_m) && TurnClears(obstacle, clearance_m);
}

bool GraspSweep::PadsClear(const scene::Box& obstacle, double clearance_m) const {
  const double gap_m = clearance_m + kGraspSweepStepM;
  for (const scene::Box& p : pads_) {
    if (scene::FootprintsOverlap(p, obstacle, gap_m)) return false;
  }
  return true;
}

bool GraspSweep::TurnClears(const scene::Box& obstacle, double clearance_m) const {
  const double gap_m = clearance_m + kGraspSweepStepM;
  if (steps_ < 0 || !scene::FootprintsOverlap(disc_, obstacle, gap_m)) return true;
  for (const scene::Box& c : Turns()) {
    if (scene::FootprintsOverlap(c, obstacle, gap_m)) return false;
  }
  return true;
}

double GraspPadOverlapM(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_TB, const std::vector<PadBox>& pads) {
  Eigen::Vector3d cube_lo, cube_hi;
  GraspSweepAabb(size_m, GraspAlignedX_TB(X_TB), cube_lo, cube_hi);
  double overlap_m = std::numeric_limits<double>::infinity();
  for (const PadBox& p : pads) {
    Eigen::Vector3d lo, hi;
    GraspSweepAabb(p.size_m, p.X_TS, lo, hi);
    // along the face: the tool's x axis
    overlap_m = std::min(overlap_m, std::max(0.0, std::min(hi.x(), cube_hi.x()) - std::max(lo.x(), cube_lo.x())));
  }
  return overlap_m;
}

}  // namespace pushtamp::tamp
