#include "engine/render/camera.h"

#include <cmath>
#include <numbers>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::render {

Camera Camera::Perspective(int width_px, int height_px, double fov_y_rad, double near_m,
                           double far_m, const Eigen::Isometry3d& X_WC) {
  if (width_px <= 0 || height_px <= 0) throw Error("camera: image size must be positive");
  if (!(fov_y_rad > 0.0 && fov_y_rad < std::numbers::pi)) throw Error("camera: fov must be in (0, 180) degrees");
  if (!(near_m > 0.0 && far_m > near_m)) throw Error("camera: need 0 < near < far");
  Camera c;
  c.projection = Projection::kPerspective;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fy = 0.5 * height_px / std::tan(0.5 * fov_y_rad);
  c.fx = c.fy;
  c.cx = 0.5 * width_px - 0.5;
  c.cy = 0.5 * height_px - 0.5;
  c.near_m = near_m;
  c.far_m = far_m;
  c.X_WC = X_WC;
  return c;
}

Camera Camera::Orthographic(int width_px, int height_px, double view_height_m, double near_m,
                            double far_m, const Eigen::Isometry3d& X_WC) {
  if (width_px <= 0 || height_px <= 0) throw Error("camera: image size must be positive");
  if (!(view_height_m > 0.0)) throw Error("camera: orthographic view height must be positive");
  if (!(far_m > near_m)) throw Error("camera: need near < far");
  Camera c;
  c.projection = Projection::kOrthographic;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fy = height_px / view_height_m;
  c.fx = c.fy;
  c.cx = 0.5 * width_px - 0.5;
  c.cy = 0.5 * height_px - 0.5;
  c.near_m = near_m;
  c.far_m = far_m;
  c.X_WC = X_WC;
  return c;
}

Camera Camera::Resized(int width_px, int height_px) const {
  if (width_px <= 0 || height_px <= 0) throw Error("camera: image size must be positive");
  Camera c = *this;
  const double sx = static_cast<double>(width_px) / this->width_px;
  const double sy = static_cast<double>(height_px) / this->height_px;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx = fx * sx;
  c.fy = fy * sy;
  // pixel edges scale, so centres map as (c + 0.5) * s - 0.5
  c.cx = (cx + 0.5) * sx - 0.5;
  c.cy = (cy + 0.5) * sy - 0.5;
  return c;
}

Eigen::Matrix4f Camera::ViewMatrix() const { return X_WC.inverse().matrix().cast<float>(); }

Eigen::Matrix4f Camera::ProjectionMatrix() const {
  // maps C (x right, y down, z forward) to clip space so that pixel centres land where
  // Project() puts them once the read-back image is flipped to row 0 at the top
  const double W = width_px, H = height_px, n = near_m, f = far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  const double ax = 2.0 * (cx + 0.5) / W - 1.0;  // x_ndc = 2 (u + 0.5) / W - 1
  const double ay = 1.0 - 2.0 * (cy + 0.5) / H;  // y_ndc = 1 - 2 (v + 0.5) / H
  if (projection == Projection::kPerspective) {
    P(0, 0) = 2.0 * fx / W;
    P(0, 2) = ax;
    P(1, 1) = -2.0 * fy / H;
    P(1, 2) = ay;
    P(2, 2) = (f + n) / (f - n);
    P(2, 3) = -2.0 * f * n / (f - n);
    P(3, 2) = 1.0;
  } else {
    P(0, 0) = 2.0 * fx / W;
    P(0, 3) = ax;
    P(1, 1) = -2.0 * fy / H;
    P(1, 3) = ay;
    P(2, 2) = 2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
  }
  return P.cast<float>();
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p_C) const {
  if (projection == Projection::kPerspective) {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  return {fx * p_C.x() + cx, fy * p_C.y() + cy};
}

Eigen::Vector3d Camera::BackProject(double u, double v, double depth_m) const {
  if (projection == Projection::kPerspective) {
    return {(u - cx) / fx * depth_m, (v - cy) / fy * depth_m, depth_m};
  }
  return {(u - cx) / fx, (v - cy) / fy, depth_m};
}

void Camera::PixelRay(double u, double v, Eigen::Vector3d* origin_W,
                      Eigen::Vector3d* direction_W) const {
  if (projection == Projection::kPerspective) {
    *origin_W = X_WC.translation();
    *direction_W = (X_WC.linear() * BackProject(u, v, 1.0)).normalized();
  } else {
    *origin_W = X_WC * BackProject(u, v, 0.0);
    *direction_W = X_WC.linear().col(2);
  }
}

double Camera::LinearizeDepth(double window_depth) const {
  const double n = near_m, f = far_m;
  if (projection == Projection::kPerspective) {
    const double z_ndc = 2.0 * window_depth - 1.0;
    return 2.0 * f * n / ((f + n) - z_ndc * (f - n));
  }
  return n + window_depth * (f - n);
}

double Camera::FovYRad() const { return 2.0 * std::atan(0.5 * height_px / fy); }

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& up_W) {
  const Eigen::Vector3d z = target_W - eye_W;
  if (z.norm() < 1e-12) throw Error("camera: eye and target coincide");
  const Eigen::Vector3d z_C = z.normalized();
  // image y points down, so -up projected off the view direction
  Eigen::Vector3d y_C = -(up_W - up_W.dot(z_C) * z_C);
  if (y_C.norm() < 1e-9) throw Error("camera: up direction is parallel to the view direction");
  y_C.normalize();
  const Eigen::Vector3d x_C = y_C.cross(z_C);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x_C;
  X_WC.linear().col(1) = y_C;
  X_WC.linear().col(2) = z_C;
  X_WC.translation() = eye_W;
  return X_WC;
}

Camera CameraFromJson(const nlohmann::json& j, const std::string& field, const std::string& source) {
  if (!j.is_object()) throw FieldError(source, field, "expected an object");
  JsonReader r(j, field, source);
  const std::string projection = r.Has("projection") ? r.String("projection") : "perspective";
  const long long w = r.Integer("width_px"), h = r.Integer("height_px");
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384) {
    throw FieldError(source, r.Child("width_px"), "image size must be in 1..16384");
  }
  const double near_m = r.Positive("near_m"), far_m = r.Positive("far_m");
  if (far_m <= near_m) throw FieldError(source, r.Child("far_m"), "must exceed near_m");
  const Eigen::Vector3d eye = r.Numbers("eye_m", 3), target = r.Numbers("target_m", 3),
                        up = r.Numbers("up", 3);
  Eigen::Isometry3d X_WC;
  try {
    X_WC = LookAt(eye, target, up);
  } catch (const Error& e) {
    throw FieldError(source, r.Child("up"), e.what());
  }
  if (projection == "perspective") {
    const double fov_deg = r.Positive("fov_y_deg");
    if (fov_deg >= 180.0) throw FieldError(source, r.Child("fov_y_deg"), "must be below 180");
    return Camera::Perspective(static_cast<int>(w), static_cast<int>(h),
                               fov_deg * std::numbers::pi / 180.0, near_m, far_m, X_WC);
  }
  if (projection == "orthographic") {
    return Camera::Orthographic(static_cast<int>(w), static_cast<int>(h), r.Positive("view_height_m"),
                                near_m, far_m, X_WC);
  }
  throw FieldError(source, r.Child("projection"), "expected \"perspective\" or \"orthographic\"");
}

nlohmann::json CameraToJson(const Camera& c) {
  const Eigen::Vector3d eye = c.X_WC.translation();
  const Eigen::Vector3d target = eye + c.X_WC.linear().col(2);
  const Eigen::Vector3d up = -c.X_WC.linear().col(1);
  nlohmann::json j;
  j["projection"] = c.projection == Camera::Projection::kPerspective ? "perspective" : "orthographic";
  j["width_px"] = c.width_px;
  j["height_px"] = c.height_px;
  if (c.projection == Camera::Projection::kPerspective) {
    j["fov_y_deg"] = c.FovYRad() * 180.0 / std::numbers::pi;
  } else {
    j["view_height_m"] = c.height_px / c.fy;
  }
  j["near_m"] = c.near_m;
  j["far_m"] = c.far_m;
  j["eye_m"] = {eye.x(), eye.y(), eye.z()};
  j["target_m"] = {target.x(), target.y(), target.z()};
  j["up"] = {up.x(), up.y(), up.z()};
  j["fx"] = c.fx;
  j["fy"] = c.fy;
  j["cx"] = c.cx;
  j["cy"] = c.cy;
  return j;
}

}  // namespace pushtamp::render
