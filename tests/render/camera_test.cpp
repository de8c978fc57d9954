#include "engine/render/camera.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace pushtamp::render {
namespace {

// where opengl puts a point: clip -> ndc -> pixel centre coordinates, rows top-down
Eigen::Vector3d GlPixel(const Camera& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector4d clip = (camera.ProjectionMatrix().cast<double>() * camera.ViewMatrix().cast<double>()) *
                               p_W.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  const double u = 0.5 * (ndc.x() + 1.0) * camera.width_px - 0.5;
  const double v = 0.5 * (1.0 - ndc.y()) * camera.height_px - 0.5;
  return {u, v, 0.5 * (ndc.z() + 1.0)};
}

Camera BinCamera() {
  return Camera::Perspective(640, 480, 65.0 * std::numbers::pi / 180.0, 0.1, 1.0,
                             LookAt({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, {1.0, 0.0, 0.0}));
}

TEST(Camera, LookAtIsARotationWithUpAtTheTopOfTheImage) {
  const Eigen::Isometry3d X_WC = LookAt({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, {1.0, 0.0, 0.0});
  EXPECT_NEAR((X_WC.linear().transpose() * X_WC.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, 1e-12);
  // z looks down, image up (-y) is world +x, image right is world -y
  EXPECT_NEAR((X_WC.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((-X_WC.linear().col(1) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X_WC.linear().col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_THROW(LookAt({0, 0, 1}, {0, 0, 0}, {0, 0, 1}), Error);
}

TEST(Camera, GlProjectionAgreesWithProjectForPerspectiveAndOrthographic) {
  const Camera persp = BinCamera();
  const Camera ortho = Camera::Orthographic(200, 100, 0.4, 0.05, 1.0, persp.X_WC);
  for (const Camera* camera : {&persp, &ortho}) {
    for (const Eigen::Vector3d& p_W : {Eigen::Vector3d(0.5, 0.0, 0.0), Eigen::Vector3d(0.62, -0.1, 0.05),
                                       Eigen::Vector3d(0.41, 0.17, 0.2)}) {
      const Eigen::Vector3d p_C = camera->X_WC.inverse() * p_W;
      const Eigen::Vector2d uv = camera->Project(p_C);
      const Eigen::Vector3d gl = GlPixel(*camera, p_W);
      EXPECT_NEAR(gl.x(), uv.x(), 1e-3);
      EXPECT_NEAR(gl.y(), uv.y(), 1e-3);
      // window depth linearises back to z in C
      EXPECT_NEAR(camera->LinearizeDepth(gl.z()), p_C.z(), 1e-5);
      // and back-projection inverts projection
      EXPECT_NEAR((camera->BackProject(uv.x(), uv.y(), p_C.z()) - p_C).norm(), 0.0, 1e-9);
    }
  }
}

TEST(Camera, PerspectiveIntrinsicsFollowTheFieldOfView) {
  const Camera c = BinCamera();
  EXPECT_NEAR(c.fy, 240.0 / std::tan(32.5 * std::numbers::pi / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.cy, 239.5);
  EXPECT_NEAR(c.FovYRad(), 65.0 * std::numbers::pi / 180.0, 1e-12);
  // the optical axis hits the image centre
  const Eigen::Vector2d centre = c.Project(c.X_WC.inverse() * Eigen::Vector3d(0.5, 0.0, 0.0));
  EXPECT_NEAR(centre.x(), 319.5, 1e-9);
  EXPECT_NEAR(centre.y(), 239.5, 1e-9);
  // world +x is up the image, +y to the left
  const Eigen::Vector2d far = c.Project(c.X_WC.inverse() * Eigen::Vector3d(0.6, 0.0, 0.0));
  const Eigen::Vector2d left = c.Project(c.X_WC.inverse() * Eigen::Vector3d(0.5, 0.1, 0.0));
  EXPECT_LT(far.y(), centre.y());
  EXPECT_LT(left.x(), centre.x());
}

TEST(Camera, ResizedKeepsTheFieldOfView) {
  const Camera c = BinCamera();
  const Camera small = c.Resized(100, 75);
  EXPECT_NEAR(small.FovYRad(), c.FovYRad(), 1e-12);
  // a point lands at the same fraction of the image
  const Eigen::Vector3d p_C = c.X_WC.inverse() * Eigen::Vector3d(0.6, 0.1, 0.02);
  EXPECT_NEAR((c.Project(p_C).x() + 0.5) / 640.0, (small.Project(p_C).x() + 0.5) / 100.0, 1e-12);
  EXPECT_NEAR((c.Project(p_C).y() + 0.5) / 480.0, (small.Project(p_C).y() + 0.5) / 75.0, 1e-12);
}

TEST(Camera, PixelRayPassesThroughThePixel) {
  const Camera c = BinCamera();
  Eigen::Vector3d o, d;
  c.PixelRay(100.0, 400.0, &o, &d);
  EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  const Eigen::Vector3d p_C = c.X_WC.inverse() * (o + 0.37 * d);
  const Eigen::Vector2d uv = c.Project(p_C);
  EXPECT_NEAR(uv.x(), 100.0, 1e-9);
  EXPECT_NEAR(uv.y(), 400.0, 1e-9);
}

TEST(Camera, JsonRoundTripAndFieldErrors) {
  const Camera c = BinCamera();
  const Camera back = CameraFromJson(CameraToJson(c), "camera", "t.json");
  EXPECT_EQ(back.width_px, 640);
  EXPECT_NEAR(back.fy, c.fy, 1e-9);
  EXPECT_NEAR((back.X_WC.matrix() - c.X_WC.matrix()).norm(), 0.0, 1e-9);

  nlohmann::json j = CameraToJson(c);
  j["far_m"] = 0.05;
  try {
    CameraFromJson(j, "camera", "t.json");
    FAIL() << "far < near accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("camera.far_m"), std::string::npos) << e.what();
  }
  j = CameraToJson(c);
  j["projection"] = "fisheye";
  EXPECT_THROW(CameraFromJson(j, "camera", "t.json"), Error);
  j = CameraToJson(c);
  j["up"] = {0.0, 0.0, 1.0};  // parallel to the view
  EXPECT_THROW(CameraFromJson(j, "camera", "t.json"), Error);
}

}  // namespace
}  // namespace pushtamp::render
