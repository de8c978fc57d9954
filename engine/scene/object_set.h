#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/scene/scene.h"

namespace pushtamp::scene {

// one object of an object set (assets/objects/index.json, written by scripts/make_objects.py)
struct ObjectSpec {
  std::string name;
  Shape::Kind kind = Shape::Kind::kBox;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // a box's size; else the bounding box in its frame
  double radius_m = 0.0, length_m = 0.0;             // a cylinder's
  std::string mesh_file;                             // a mesh's, as a scene names it (under the assets if it lies there)
  int convex_parts = 0;                              // a mesh's parts, as the index gives them
  double mass_kg = 0.0;
  double friction = 1.0;
};

struct ObjectSet {
  std::filesystem::path file;
  std::vector<ObjectSpec> objects;

  // throws pushtamp::Error naming the set's file and the objects it holds for an unknown name
  const ObjectSpec& Find(const std::string& name) const;
};

// reads an object set index: strict, every error names the file and the field
// ("index.json: field 'objects[3].radius_m': ..."); a mesh's file (relative to the index) must
// read and agree with the index's size_m (within 1 micrometre) and convex_parts
ObjectSet LoadObjectSet(const std::filesystem::path& index_file);
// assets/objects/index.json
ObjectSet DefaultObjectSet();

// a block of this object named `name` with its frame at X_WB (shape, size, mass and friction set)
Box MakeObject(const ObjectSpec& spec, const std::string& name, const Eigen::Isometry3d& X_WB);

}  // namespace pushtamp::scene
