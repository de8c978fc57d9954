#include "ui/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushtamp::ui {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxPitchRad = 89.0 * kPi / 180.0;
}  // namespace

OrbitCamera OrbitCamera::FromDefaults(const OrbitDefaults& d) {
  OrbitCamera c;
  c.target_m = d.target_m;
  c.yaw_rad = d.yaw_deg * kPi / 180.0;
  c.pitch_rad = d.pitch_deg * kPi / 180.0;
  c.distance_m = d.distance_m;
  c.fov_y_rad = d.fov_y_deg * kPi / 180.0;
  c.near_m = d.near_m;
  c.far_m = d.far_m;
  c.min_distance_m = d.min_distance_m;
  c.max_distance_m = d.max_distance_m;
  return c;
}

Eigen::Vector3d OrbitCamera::Eye() const {
  // yaw 0 looks from +x towards the target
  const Eigen::Vector3d offset(std::cos(pitch_rad) * std::cos(yaw_rad), std::cos(pitch_rad) * std::sin(yaw_rad),
                               std::sin(pitch_rad));
  return target_m + distance_m * offset;
}

render::Camera OrbitCamera::ToCamera(int width_px, int height_px) const {
  return render::Camera::Perspective(std::max(width_px, 1), std::max(height_px, 1), fov_y_rad, near_m, far_m,
                                     render::LookAt(Eye(), target_m, Eigen::Vector3d::UnitZ()));
}

void OrbitCamera::Orbit(double dx_px, double dy_px, double rad_per_px) {
  yaw_rad -= dx_px * rad_per_px;
  pitch_rad = std::clamp(pitch_rad + dy_px * rad_per_px, -kMaxPitchRad, kMaxPitchRad);
}

void OrbitCamera::Pan(double dx_px, double dy_px, double m_per_px) {
  // camera right and up in world, from the look-at frame (x right, y down the image)
  const Eigen::Isometry3d X_WC = render::LookAt(Eye(), target_m, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d right_W = X_WC.linear().col(0);
  const Eigen::Vector3d down_W = X_WC.linear().col(1);
  const double scale = m_per_px * distance_m;
  target_m += (-dx_px * right_W - dy_px * down_W) * scale;
}

void OrbitCamera::Zoom(double factor) {
  distance_m = std::clamp(distance_m * factor, min_distance_m, max_distance_m);
}

std::optional<double> RayBoxDistance(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                                     const scene::Box& box) {
  const Eigen::Isometry3d X_BW = box.X_WB().inverse();
  const Eigen::Vector3d o = X_BW * origin_W;
  const Eigen::Vector3d d = X_BW.linear() * direction_W;
  const Eigen::Vector3d half = 0.5 * box.size_m;
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < -half[i] || o[i] > half[i]) return std::nullopt;
      continue;
    }
    double t0 = (-half[i] - o[i]) / d[i];
    double t1 = (half[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return std::nullopt;
  }
  if (t_far < 0.0) return std::nullopt;
  return std::max(t_near, 0.0);
}

std::optional<PickHit> PickBox(const scene::Scene& scene, const Eigen::Vector3d& origin_W,
                               const Eigen::Vector3d& direction_W) {
  std::optional<PickHit> best;
  auto consider = [&](const scene::Box& box) {
    const auto t = RayBoxDistance(origin_W, direction_W, box);
    if (t && (!best || *t < best->t_m)) best = PickHit{box.name, *t, origin_W + *t * direction_W};
  };
  for (const auto& b : scene.blocks) consider(b);
  for (const auto& w : scene.walls) consider(w);
  consider(scene.plate);
  return best;
}

}  // namespace pushtamp::ui
