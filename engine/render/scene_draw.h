#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/render/renderer.h"
#include "engine/robot/kinematic_tree.h"
#include "engine/scene/scene.h"

namespace pushtamp::render {

// what of a scene to draw
struct SceneDrawOptions {
  bool floor = true;
  bool walls = true;
  bool blocks = true;
  bool plate = true;
  double floor_half_extent_m = 1.0;  // a square floor slab, top face at z = 0
  double floor_thickness_m = 0.01;
  // the robot: drawn when set, at positions q (the tree's full position vector)
  const robot::KinematicTree* robot = nullptr;
  Eigen::VectorXd robot_q;
};

// draw items plus the body-id table: body_names[id] names the body drawn with that id
// (id 0 = "" nothing). ids: 1 floor (if drawn), then walls, blocks, plate, robot links,
// in scene order. the ids are stable for a given scene layout and options.
struct SceneDrawList {
  std::vector<DrawItem> items;
  std::vector<std::string> body_names{""};
  std::vector<std::uint32_t> wall_ids, block_ids, robot_ids;
  std::uint32_t floor_id = kNoBody, plate_id = kNoBody;

  // kNoBody if absent
  std::uint32_t IdOf(const std::string& body_name) const;
};

// colours used for scene parts (flat-shaded masks do not depend on them)
struct ScenePalette {
  Eigen::Vector4f floor{0.55f, 0.55f, 0.58f, 1.0f};
  Eigen::Vector4f wall{0.62f, 0.45f, 0.30f, 1.0f};
  Eigen::Vector4f block{0.85f, 0.20f, 0.15f, 1.0f};
  Eigen::Vector4f plate{0.25f, 0.45f, 0.80f, 1.0f};
};

// the scene (and robot) as draw items. robot visual meshes are loaded through the renderer's
// assimp cache; throws pushtamp::Error for a bad robot_q size or an unreadable mesh.
SceneDrawList BuildSceneDrawList(Renderer& renderer, const scene::Scene& scene,
                                 const SceneDrawOptions& options = {}, const ScenePalette& palette = {});

// the draw item of one scene object in its true shape: a box, a cylinder, or its mesh file
// (through the renderer's cache); throws pushtamp::Error for a mesh it cannot read
DrawItem ObjectDrawItem(Renderer& renderer, const scene::Box& object, const Eigen::Vector4f& rgba,
                        std::uint32_t body_id);

// the draw item of one robot visual shape (mesh handle from the renderer)
DrawItem ShapeDrawItem(Renderer& renderer, const robot::Shape& shape, const Eigen::Isometry3d& X_WL,
                       std::uint32_t body_id);

}  // namespace pushtamp::render
