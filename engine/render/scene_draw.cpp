#include "engine/render/scene_draw.h"

#include "engine/common/error.h"
#include "engine/scene/shape_mesh.h"

namespace pushtamp::render {

std::uint32_t SceneDrawList::IdOf(const std::string& body_name) const {
  for (size_t i = 1; i < body_names.size(); ++i) {
    if (body_names[i] == body_name) return static_cast<std::uint32_t>(i);
  }
  return kNoBody;
}

DrawItem ShapeDrawItem(Renderer& renderer, const robot::Shape& shape, const Eigen::Isometry3d& X_WL,
                       std::uint32_t body_id) {
  DrawItem item;
  item.X_WM = X_WL * shape.X_LS;
  item.rgba = shape.rgba.cast<float>();
  item.body_id = body_id;
  switch (shape.kind) {
    case robot::Shape::Kind::kBox:
      item.mesh = renderer.unit_box();
      item.scale_M = shape.box_size_m.cast<float>();
      break;
    case robot::Shape::Kind::kCylinder:
      item.mesh = renderer.unit_cylinder();
      item.scale_M = Eigen::Vector3f(shape.radius_m, shape.radius_m, shape.length_m);
      break;
    case robot::Shape::Kind::kSphere:
      item.mesh = renderer.unit_sphere();
      item.scale_M = Eigen::Vector3f::Constant(static_cast<float>(shape.radius_m));
      break;
    case robot::Shape::Kind::kMesh:
      // the scale is baked into the cached mesh so normals stay right
      item.mesh = renderer.MeshFromFile(shape.mesh_path, shape.mesh_scale.cast<float>());
      break;
  }
  return item;
}

DrawItem ObjectDrawItem(Renderer& renderer, const scene::Box& object, const Eigen::Vector4f& rgba,
                        std::uint32_t body_id) {
  DrawItem item;
  item.X_WM = object.X_WB();
  item.rgba = rgba;
  item.body_id = body_id;
  switch (object.shape.kind) {
    case scene::Shape::Kind::kBox:
      item.mesh = renderer.unit_box();
      item.scale_M = object.size_m.cast<float>();
      break;
    case scene::Shape::Kind::kCylinder:
      item.mesh = renderer.unit_cylinder();
      item.scale_M = Eigen::Vector3d(object.shape.radius_m, object.shape.radius_m, object.shape.length_m).cast<float>();
      break;
    case scene::Shape::Kind::kMesh:
      // every part of the file, as it is (the parts' union is the true shape)
      if (!object.shape.mesh) throw Error("render: object '" + object.name + "' is a mesh with no mesh read");
      item.mesh = renderer.MeshFromFile(object.shape.mesh->file);
      break;
  }
  return item;
}

SceneDrawList BuildSceneDrawList(Renderer& renderer, const scene::Scene& scene, const SceneDrawOptions& options,
                                 const ScenePalette& palette) {
  SceneDrawList list;
  auto add_body = [&](const std::string& name) {
    list.body_names.push_back(name);
    return static_cast<std::uint32_t>(list.body_names.size() - 1);
  };
  auto add_box = [&](const scene::Box& box, const Eigen::Vector4f& rgba, std::uint32_t id) {
    DrawItem item;
    item.mesh = renderer.unit_box();
    item.X_WM = box.X_WB();
    item.scale_M = box.size_m.cast<float>();
    item.rgba = rgba;
    item.body_id = id;
    list.items.push_back(item);
  };

  if (options.floor) {
    list.floor_id = add_body("floor");
    scene::Box floor;
    floor.size_m = Eigen::Vector3d(2 * options.floor_half_extent_m, 2 * options.floor_half_extent_m,
                                   options.floor_thickness_m);
    floor.p_WB = Eigen::Vector3d(0, 0, -0.5 * options.floor_thickness_m);
    add_box(floor, palette.floor, list.floor_id);
  }
  if (options.walls) {
    for (const scene::Box& wall : scene.walls) {
      const std::uint32_t id = add_body(wall.name);
      list.wall_ids.push_back(id);
      add_box(wall, palette.wall, id);
    }
  }
  if (options.blocks) {
    for (const scene::Box& block : scene.blocks) {
      const std::uint32_t id = add_body(block.name);
      list.block_ids.push_back(id);
      list.items.push_back(ObjectDrawItem(renderer, block, palette.block, id));
    }
  }
  if (options.plate && scene.plate.size_m.minCoeff() > 0.0) {
    list.plate_id = add_body(scene.plate.name.empty() ? "plate" : scene.plate.name);
    add_box(scene.plate, palette.plate, list.plate_id);
  }
  if (options.robot) {
    const robot::KinematicTree& tree = *options.robot;
    if (options.robot_q.size() != tree.num_positions()) {
      throw Error("render: robot positions have " + std::to_string(options.robot_q.size()) + " entries, the " +
                  tree.name() + " needs " + std::to_string(tree.num_positions()));
    }
    const std::vector<Eigen::Isometry3d> X_WL = tree.LinkPoses(options.robot_q);
    for (size_t i = 0; i < tree.links().size(); ++i) {
      const robot::Link& link = tree.links()[i];
      if (link.visuals.empty()) continue;
      const std::uint32_t id = add_body(link.name);
      list.robot_ids.push_back(id);
      for (const robot::Shape& shape : link.visuals) list.items.push_back(ShapeDrawItem(renderer, shape, X_WL[i], id));
    }
  }
  return list;
}

}  // namespace pushtamp::render
