#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace pushtamp::scene {

// scene json schema versions: 1 holds boxes only; 2 adds an optional "shape" to a block
// (docs/objects.md). a scene of boxes only is written as version 1, so every build reads it
inline constexpr int kSchemaVersion = 2;       // the newest version read
inline constexpr int kBoxesSchemaVersion = 1;  // written when every object is a box

struct ShapeMesh;  // a mesh's convex parts, engine/scene/shape_mesh.h

// what a scene object is shaped like, in its own frame B
struct Shape {
  enum class Kind { kBox, kCylinder, kMesh };
  Kind kind = Kind::kBox;  // a box's size is the object's size_m, centred on B's origin
  double radius_m = 0.0;   // cylinder: its axis is B's z, centred on B's origin
  double length_m = 0.0;
  std::string mesh_file;                  // mesh: the path as the scene file gives it
  std::shared_ptr<const ShapeMesh> mesh;  // mesh: what was read from it (frame B = the file's frame)
};

// "box", "cylinder", "mesh"
const char* ShapeKindName(Shape::Kind kind);

// a rigid object: a wall, a block (a cube, or any shape) or the plate; its pose is frame B in
// world (a box's or cylinder's centre; a mesh's file frame). the pose is kept as position + unit
// quaternion so json round trips are exact. the name stays Box: most objects are boxes, and
// walls and the plate always are
struct Box {
  std::string name;
  // a box's size; for another shape its bounding box in B (SetCylinder / SetMesh keep it so)
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  double mass_kg = 0.0;  // 0 = static
  double friction = 1.0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();

  Eigen::Isometry3d X_WB() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q_WB.toRotationMatrix();
    X.translation() = p_WB;
    return X;
  }
  void set_X_WB(const Eigen::Isometry3d& X) {
    p_WB = X.translation();
    q_WB = Eigen::Quaterniond(X.rotation()).normalized();
  }
  Shape shape;  // a box unless set
  bool is_box() const { return shape.kind == Shape::Kind::kBox; }
};

// make an object a cylinder (size_m becomes its bounding box: 2r x 2r x length)
void SetCylinder(Box& object, double radius_m, double length_m);
// make an object a mesh read from mesh_file (size_m becomes the mesh's bounding box in B)
void SetMesh(Box& object, const std::string& mesh_file, std::shared_ptr<const ShapeMesh> mesh);
// the centre of the object's bounding box in B: zero but for a mesh whose file frame is off it
Eigen::Vector3d BoundsCentre_B(const Box& object);
// the lowest and highest world z of the object's true shape
std::pair<double, double> HeightRange_W(const Box& object);


// the bin's nominal geometry; the walls themselves are boxes that can move
struct BinSpec {
  Eigen::Vector2d center_xy_m{0.50, 0.00};
  Eigen::Vector2d inner_size_m{0.26, 0.38};
  double wall_thickness_m = 0.05;
  double wall_height_m = 0.05;
  double wall_mass_kg = 5.0;
  double wall_friction = 0.5;
};

struct RobotStart {
  std::array<double, 7> q_rad{0.0, 0.0, 0.0, -0.5, 0.0, 0.5, 0.0};
  double finger_m = 0.02;  // each finger's opening from the centre
};

// what physics left in a scene it made ("authors"), as the generator found it: names of blocks
// and walls. pairs are (block, what it touches / rests on / leans on)
struct PhysicsLeft {
  std::vector<std::pair<std::string, std::string>> touching;  // block pairs in contact, each once
  std::vector<std::string> tilted;                            // no face flat on what is under it
  std::vector<std::pair<std::string, std::string>> resting_on;  // a block not on the floor, on another
  std::vector<std::pair<std::string, std::string>> leaning_on_wall;  // a tilted block against a wall
  std::vector<std::string> uprighted;  // set upright by the authors' rule before the settle
  bool settled = true;                 // every body came to rest
  int restarts = 0;                    // fresh-world settles that moved a cube (a scene held only by contact history)
};

// how a scene was made, kept for reproducibility
struct Provenance {
  std::string generator;  // "uniform", "interlock", "cluster", "dropped", "authors", or "" for hand-made
  unsigned long long seed = 0;
  std::optional<PhysicsLeft> physics_left;  // "authors": what the generator's physics left
};

struct Scene {
  BinSpec bin;
  std::vector<Box> walls;   // wall_x_min, wall_x_max, wall_y_min, wall_y_max
  std::vector<Box> blocks;  // block_0 ... block_{n-1}
  Box plate;
  RobotStart robot;
  Provenance provenance;

  const Box* FindBlock(const std::string& name) const;
  Box* FindBlock(const std::string& name);
};

// the four walls at their nominal poses for a bin spec
std::vector<Box> MakeWalls(const BinSpec& bin);

// a default plate: 0.20 x 0.50 x 0.002 centred at (0.00, 0.50)
Box MakeDefaultPlate();

// true if the box's footprint lies inside the bin's inner rectangle (tolerance in metres)
bool FootprintInsideBin(const Box& box, const BinSpec& bin, double tolerance_m);
// true if the box's footprint lies on the plate
bool FootprintOnPlate(const Box& box, const Box& plate, double tolerance_m);

// the four footprint corners (x, y) of a box in world: its B x-y rectangle (a box upright in
// world). for another shape: the corners of the world x-y rectangle around its bounding box in
// B, whatever its pose (a lying cylinder's too)
std::array<Eigen::Vector2d, 4> FootprintCorners(const Box& box);

}  // namespace pushtamp::scene
