#pragma once

#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace pushtamp::render {

// a pinhole or orthographic camera. the camera frame C follows the computer-vision
// convention: x to the image's right, y down the image, z along the view (depth > 0 in front).
// pixel (u, v) has its centre at (u, v): column u, row v, row 0 at the top of the image.
//   perspective:  u = fx * x / z + cx,  v = fy * y / z + cy   (fx, fy in pixels)
//   orthographic: u = fx * x + cx,      v = fy * y + cy       (fx, fy in pixels per metre)
// "depth" everywhere is z in C (distance along the optical axis), in metres.
struct Camera {
  enum class Projection { kPerspective, kOrthographic };
  Projection projection = Projection::kPerspective;
  int width_px = 640;
  int height_px = 480;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double near_m = 0.1;
  double far_m = 1.0;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();

  // square pixels, principal point at the image centre; fov_y is the full vertical angle
  static Camera Perspective(int width_px, int height_px, double fov_y_rad, double near_m,
                            double far_m, const Eigen::Isometry3d& X_WC);
  // square pixels; view_height_m is the vertical extent of the image in metres
  static Camera Orthographic(int width_px, int height_px, double view_height_m, double near_m,
                             double far_m, const Eigen::Isometry3d& X_WC);

  // a copy at another resolution with the same field of view (intrinsics scaled)
  Camera Resized(int width_px, int height_px) const;

  // world -> camera frame; camera frame -> opengl clip coordinates (column-major friendly)
  Eigen::Matrix4f ViewMatrix() const;
  Eigen::Matrix4f ProjectionMatrix() const;

  // pixel coordinates (u, v) and depth of a point in C
  Eigen::Vector2d Project(const Eigen::Vector3d& p_C) const;
  // the point in C seen at pixel (u, v) at the given depth
  Eigen::Vector3d BackProject(double u, double v, double depth_m) const;
  // a ray through pixel (u, v) in world: origin and unit direction
  void PixelRay(double u, double v, Eigen::Vector3d* origin_W, Eigen::Vector3d* direction_W) const;

  // opengl window depth in [0, 1] -> depth in metres (z in C)
  double LinearizeDepth(double window_depth) const;

  // horizontal and vertical field of view of a perspective camera, radians
  double FovYRad() const;
};

// X_WC for a camera at eye looking at target; up_W is the world direction that should point up
// in the image (it must not be parallel to the view). throws Error if it is.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& up_W);

// a camera from json: {"projection": "perspective"|"orthographic", "width_px", "height_px",
// "fov_y_deg" (perspective) or "view_height_m" (orthographic), "near_m", "far_m",
// "eye_m": [x,y,z], "target_m": [x,y,z], "up": [x,y,z]}. errors name source and field.
Camera CameraFromJson(const nlohmann::json& j, const std::string& field, const std::string& source);
nlohmann::json CameraToJson(const Camera& camera);

}  // namespace pushtamp::render
