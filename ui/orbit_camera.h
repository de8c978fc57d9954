#pragma once

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "engine/render/camera.h"
#include "engine/scene/scene.h"
#include "ui/studio_config.h"

namespace pushtamp::ui {

// a turntable camera around a target point, z up: yaw about world z, pitch above the xy plane
struct OrbitCamera {
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0, pitch_rad = 0.5, distance_m = 1.0;
  double fov_y_rad = 0.8, near_m = 0.02, far_m = 8.0;
  double min_distance_m = 0.1, max_distance_m = 10.0;

  static OrbitCamera FromDefaults(const OrbitDefaults& d);

  Eigen::Vector3d Eye() const;
  // a render camera of the given size looking at the target
  render::Camera ToCamera(int width_px, int height_px) const;

  // mouse drags in pixels; pan moves the target in the view plane; zoom multiplies the distance
  void Orbit(double dx_px, double dy_px, double rad_per_px);
  void Pan(double dx_px, double dy_px, double m_per_px);
  void Zoom(double factor);
};

// what a ray through the 3d view met first
struct PickHit {
  std::string body;  // a block, wall or the plate
  double t_m = 0.0;  // along the unit ray
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

// the distance along a unit ray to an oriented box, if it meets it (slab test in the box frame)
std::optional<double> RayBoxDistance(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                                     const scene::Box& box);

// the nearest block, wall or plate on the ray
std::optional<PickHit> PickBox(const scene::Scene& scene, const Eigen::Vector3d& origin_W,
                               const Eigen::Vector3d& direction_W);

}  // namespace pushtamp::ui
