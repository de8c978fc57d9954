#include "engine/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/scene/shape_mesh.h"

namespace pushtamp::scene {

const char* ShapeKindName(Shape::Kind kind) {
  switch (kind) {
    case Shape::Kind::kBox: return "box";
    case Shape::Kind::kCylinder: return "cylinder";
    case Shape::Kind::kMesh: return "mesh";
  }
  return "?";
}

void SetCylinder(Box& object, double radius_m, double length_m) {
  object.shape = Shape{};
  object.shape.kind = Shape::Kind::kCylinder;
  object.shape.radius_m = radius_m;
  object.shape.length_m = length_m;
  object.size_m = Eigen::Vector3d(2.0 * radius_m, 2.0 * radius_m, length_m);
}

void SetMesh(Box& object, const std::string& mesh_file, std::shared_ptr<const ShapeMesh> mesh) {
  object.shape = Shape{};
  object.shape.kind = Shape::Kind::kMesh;
  object.shape.mesh_file = mesh_file;
  object.size_m = mesh ? Eigen::Vector3d(mesh->max_B - mesh->min_B) : Eigen::Vector3d::Zero();
  object.shape.mesh = std::move(mesh);
}

Eigen::Vector3d BoundsCentre_B(const Box& object) {
  if (object.shape.kind == Shape::Kind::kMesh && object.shape.mesh) {
    return 0.5 * (object.shape.mesh->min_B + object.shape.mesh->max_B);
  }
  return Eigen::Vector3d::Zero();
}

std::pair<double, double> HeightRange_W(const Box& object) {
  const Eigen::Matrix3d R = object.q_WB.toRotationMatrix();
  const double z = object.p_WB.z();
  switch (object.shape.kind) {
    case Shape::Kind::kCylinder: {
      // the axis end circles reach r sqrt(1 - a_z^2) above and below the axis ends
      const double a_z = std::clamp(R(2, 2), -1.0, 1.0);
      const double reach = std::abs(a_z) * object.shape.length_m / 2.0 + object.shape.radius_m * std::sqrt(1.0 - a_z * a_z);
      return {z - reach, z + reach};
    }
    case Shape::Kind::kMesh:
      if (object.shape.mesh) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const ConvexPart& part : object.shape.mesh->parts) {
          for (const Eigen::Vector3d& v_B : part.vertices_B) {
            const double vz = z + R.row(2).dot(v_B);
            lo = std::min(lo, vz);
            hi = std::max(hi, vz);
          }
        }
        return {lo, hi};
      }
      break;
    case Shape::Kind::kBox: break;
  }
  const double reach = R.row(2).cwiseAbs().dot(object.size_m / 2.0);
  return {z - reach, z + reach};
}

const Box* Scene::FindBlock(const std::string& name) const {
  for (const Box& b : blocks) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

Box* Scene::FindBlock(const std::string& name) {
  return const_cast<Box*>(static_cast<const Scene*>(this)->FindBlock(name));
}

std::vector<Box> MakeWalls(const BinSpec& bin) {
  const double t = bin.wall_thickness_m, h = bin.wall_height_m;
  const double ix = bin.inner_size_m.x(), iy = bin.inner_size_m.y();
  const Eigen::Vector2d c = bin.center_xy_m;
  // x walls run the full outer length; y walls sit between them with 0.5 mm play each side
  const double play_m = 0.0005;
  auto wall = [&](const std::string& name, Eigen::Vector3d size, Eigen::Vector2d xy) {
    Box w;
    w.name = name;
    w.size_m = size;
    w.mass_kg = bin.wall_mass_kg;
    w.friction = bin.wall_friction;
    w.p_WB = Eigen::Vector3d(xy.x(), xy.y(), h / 2.0);
    return w;
  };
  return {
      wall("wall_x_min", {t, iy + 2 * t, h}, {c.x() - ix / 2 - t / 2, c.y()}),
      wall("wall_x_max", {t, iy + 2 * t, h}, {c.x() + ix / 2 + t / 2, c.y()}),
      wall("wall_y_min", {ix - 2 * play_m, t, h}, {c.x(), c.y() - iy / 2 - t / 2}),
      wall("wall_y_max", {ix - 2 * play_m, t, h}, {c.x(), c.y() + iy / 2 + t / 2}),
  };
}

Box MakeDefaultPlate() {
  Box plate;
  plate.name = "plate";
  plate.size_m = {0.20, 0.50, 0.002};
  plate.mass_kg = 0.0;
  plate.friction = 1.0;
  plate.p_WB = Eigen::Vector3d(0.0, 0.5, 0.001);
  return plate;
}

std::array<Eigen::Vector2d, 4> FootprintCorners(const Box& box) {
  const Eigen::Vector3d h = box.size_m / 2.0;
  std::array<Eigen::Vector2d, 4> corners;
  if (!box.is_box()) {
    // the world rectangle around the bounding box in B
    const Eigen::Matrix3d R = box.q_WB.toRotationMatrix();
    const Eigen::Vector2d c = (box.p_WB + R * BoundsCentre_B(box)).head<2>();
    const Eigen::Vector2d reach = (R.cwiseAbs() * h).head<2>();
    corners = {c + Eigen::Vector2d(-reach.x(), -reach.y()), c + Eigen::Vector2d(reach.x(), -reach.y()),
               c + Eigen::Vector2d(reach.x(), reach.y()), c + Eigen::Vector2d(-reach.x(), reach.y())};
    return corners;
  }
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p_W = box.p_WB + box.q_WB * Eigen::Vector3d(sx[i] * h.x(), sy[i] * h.y(), 0.0);
    corners[i] = p_W.head<2>();
  }
  return corners;
}

namespace {
bool CornersInside(const Box& box, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double tol) {
  for (const Eigen::Vector2d& p : FootprintCorners(box)) {
    if (p.x() < lo.x() - tol || p.x() > hi.x() + tol || p.y() < lo.y() - tol || p.y() > hi.y() + tol) {
      return false;
    }
  }
  return true;
}
}  // namespace

bool FootprintInsideBin(const Box& box, const BinSpec& bin, double tolerance_m) {
  const Eigen::Vector2d half = bin.inner_size_m / 2.0;
  return CornersInside(box, bin.center_xy_m - half, bin.center_xy_m + half, tolerance_m);
}

bool FootprintOnPlate(const Box& box, const Box& plate, double tolerance_m) {
  // the plate is axis-aligned by construction
  const Eigen::Vector2d c = plate.p_WB.head<2>();
  const Eigen::Vector2d half = plate.size_m.head<2>() / 2.0;
  return CornersInside(box, c - half, c + half, tolerance_m);
}

}  // namespace pushtamp::scene
