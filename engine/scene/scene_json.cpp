#include "engine/scene/scene_json.h"

#include <cmath>
#include <set>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/scene/shape_mesh.h"

namespace pushtamp::scene {

using nlohmann::json;

namespace {

json PoseToJson(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {{"p_m", {p.x(), p.y(), p.z()}}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

// a box as version 1 writes it; another shape as {"kind": ...} in "shape" (version 2)
json BoxToJson(const Box& b) {
  json out = {{"name", b.name}};
  switch (b.shape.kind) {
    case Shape::Kind::kBox: out["size_m"] = {b.size_m.x(), b.size_m.y(), b.size_m.z()}; break;
    case Shape::Kind::kCylinder:
      out["shape"] = {{"kind", "cylinder"}, {"radius_m", b.shape.radius_m}, {"length_m", b.shape.length_m}};
      break;
    case Shape::Kind::kMesh: out["shape"] = {{"kind", "mesh"}, {"file", b.shape.mesh_file}}; break;
  }
  out["mass_kg"] = b.mass_kg;
  out["friction"] = b.friction;
  out["pose"] = PoseToJson(b.p_WB, b.q_WB);
  return out;
}

// the "shape" of a version 2 object: kind box (size_m), cylinder (radius_m, length_m) or mesh (file)
void ReadShape(const JsonReader& r, Box& b) {
  const std::string kind = r.String("kind");
  if (kind == "box") {
    const Eigen::VectorXd size = r.Numbers("size_m", 3);
    if ((size.array() <= 0.0).any()) throw FieldError(r.source(), r.Child("size_m"), "every size must be > 0");
    b.shape = Shape{};
    b.size_m = size;
  } else if (kind == "cylinder") {
    const double radius_m = r.Positive("radius_m");
    SetCylinder(b, radius_m, r.Positive("length_m"));
  } else if (kind == "mesh") {
    const std::string file = r.String("file");
    std::shared_ptr<const ShapeMesh> mesh;
    try {
      mesh = LoadShapeMesh(ResolveMeshFile(file, r.source()));
    } catch (const Error& e) {
      throw FieldError(r.source(), r.Child("file"), e.what());
    }
    SetMesh(b, file, std::move(mesh));
  } else {
    throw FieldError(r.source(), r.Child("kind"), "unknown shape '" + kind + "' (box, cylinder or mesh)");
  }
}

void ReadPose(const JsonReader& r, Box& b) {
  const Eigen::VectorXd p = r.Numbers("p_m", 3);
  const Eigen::VectorXd q = r.Numbers("q_wxyz", 4);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-6) {
    throw FieldError(r.source(), r.Child("q_wxyz"), "quaternion must have unit norm, has " + std::to_string(norm));
  }
  // keep the stored quaternion bits as they are so a round trip is exact
  b.p_WB = p;
  b.q_WB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Box ReadBox(const JsonReader& r, int version) {
  Box b;
  b.name = r.String("name");
  if (r.Has("shape")) {
    if (version < 2) {
      throw FieldError(r.source(), r.Child("shape"), "a shape needs schema_version 2 (this file is version 1)");
    }
    if (r.Has("size_m")) {
      throw FieldError(r.source(), r.Child("size_m"), "an object with a shape gives its size in the shape, not here");
    }
    ReadShape(r.Object("shape"), b);
  } else {
    const Eigen::VectorXd size = r.Numbers("size_m", 3);
    if ((size.array() <= 0.0).any()) throw FieldError(r.source(), r.Child("size_m"), "every size must be > 0");
    b.size_m = size;
  }
  b.mass_kg = r.NonNegative("mass_kg");
  b.friction = r.NonNegative("friction");
  ReadPose(r.Object("pose"), b);
  return b;
}

std::vector<Box> ReadBoxes(const JsonReader& root, const std::string& key, int version) {
  const json& array = root.Array(key);
  std::vector<Box> boxes;
  for (size_t i = 0; i < array.size(); ++i) {
    boxes.push_back(ReadBox(JsonReader(array[i], key + "[" + std::to_string(i) + "]", root.source()), version));
  }
  return boxes;
}

json PairsToJson(const std::vector<std::pair<std::string, std::string>>& pairs) {
  json out = json::array();
  for (const auto& [a, b] : pairs) out.push_back({a, b});
  return out;
}

json ProvenanceToJson(const Provenance& p) {
  json out = {{"generator", p.generator}, {"seed", p.seed}};
  if (p.physics_left) {
    const PhysicsLeft& l = *p.physics_left;
    out["physics_left"] = {{"touching", PairsToJson(l.touching)},     {"tilted", l.tilted},
                           {"resting_on", PairsToJson(l.resting_on)}, {"leaning_on_wall", PairsToJson(l.leaning_on_wall)},
                           {"uprighted", l.uprighted},                {"settled", l.settled}};
    // written only when a restart moved a cube, so the other scenes' files stay as they were
    if (l.restarts > 0) out["physics_left"]["restarts"] = l.restarts;
  }
  return out;
}

std::vector<std::string> ReadNames(const JsonReader& r, const std::string& key) {
  const json& a = r.Array(key);
  std::vector<std::string> out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string()) throw FieldError(r.source(), r.Child(key) + "[" + std::to_string(i) + "]", "expected a name");
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> ReadPairs(const JsonReader& r, const std::string& key) {
  const json& a = r.Array(key);
  std::vector<std::pair<std::string, std::string>> out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_array() || a[i].size() != 2 || !a[i][0].is_string() || !a[i][1].is_string()) {
      throw FieldError(r.source(), r.Child(key) + "[" + std::to_string(i) + "]", "expected a pair of names");
    }
    out.emplace_back(a[i][0].get<std::string>(), a[i][1].get<std::string>());
  }
  return out;
}

PhysicsLeft ReadPhysicsLeft(const JsonReader& r) {
  PhysicsLeft l;
  l.touching = ReadPairs(r, "touching");
  l.tilted = ReadNames(r, "tilted");
  l.resting_on = ReadPairs(r, "resting_on");
  l.leaning_on_wall = ReadPairs(r, "leaning_on_wall");
  l.uprighted = ReadNames(r, "uprighted");
  l.settled = r.Bool("settled");
  if (r.Has("restarts")) l.restarts = static_cast<int>(r.Integer("restarts"));
  if (l.restarts < 0) throw FieldError(r.source(), r.Child("restarts"), "expected a count >= 0");
  return l;
}

}  // namespace

json ToJson(const Scene& scene) {
  // version 1 while every object is a box: such a file reads as it always did, everywhere
  bool boxes_only = scene.plate.is_box();
  for (const Box& w : scene.walls) boxes_only = boxes_only && w.is_box();
  for (const Box& b : scene.blocks) boxes_only = boxes_only && b.is_box();
  json walls = json::array(), blocks = json::array();
  for (const Box& w : scene.walls) walls.push_back(BoxToJson(w));
  for (const Box& b : scene.blocks) blocks.push_back(BoxToJson(b));
  const BinSpec& bin = scene.bin;
  return {
      {"schema_version", boxes_only ? kBoxesSchemaVersion : kSchemaVersion},
      {"bin",
       {{"center_xy_m", {bin.center_xy_m.x(), bin.center_xy_m.y()}},
        {"inner_size_m", {bin.inner_size_m.x(), bin.inner_size_m.y()}},
        {"wall_thickness_m", bin.wall_thickness_m},
        {"wall_height_m", bin.wall_height_m},
        {"wall_mass_kg", bin.wall_mass_kg},
        {"wall_friction", bin.wall_friction}}},
      {"walls", walls},
      {"blocks", blocks},
      {"plate", BoxToJson(scene.plate)},
      {"robot", {{"q_start_rad", scene.robot.q_rad}, {"finger_m", scene.robot.finger_m}}},
      {"provenance", ProvenanceToJson(scene.provenance)},
  };
}

Scene FromJson(const json& j, const std::string& source, bool check_placement) {
  JsonReader root(j, "", source);
  const json& version = root.Get("schema_version");
  if (!version.is_number_integer()) throw FieldError(source, "schema_version", "expected an integer");
  const int schema = version.get<int>();
  if (schema < kBoxesSchemaVersion || schema > kSchemaVersion) {
    throw FieldError(source, "schema_version",
                     "unknown version " + version.dump() + " (this build reads " + std::to_string(kBoxesSchemaVersion) +
                         " to " + std::to_string(kSchemaVersion) + ")");
  }

  Scene s;
  const JsonReader bin = root.Object("bin");
  s.bin.center_xy_m = bin.Numbers("center_xy_m", 2);
  s.bin.inner_size_m = bin.Numbers("inner_size_m", 2);
  if ((s.bin.inner_size_m.array() <= 0.0).any()) throw FieldError(source, "bin.inner_size_m", "must be > 0");
  s.bin.wall_thickness_m = bin.Positive("wall_thickness_m");
  s.bin.wall_height_m = bin.Positive("wall_height_m");
  s.bin.wall_mass_kg = bin.Positive("wall_mass_kg");
  s.bin.wall_friction = bin.NonNegative("wall_friction");

  s.walls = ReadBoxes(root, "walls", schema);
  s.blocks = ReadBoxes(root, "blocks", schema);
  s.plate = ReadBox(root.Object("plate"), schema);

  const JsonReader robot = root.Object("robot");
  const Eigen::VectorXd q = robot.Numbers("q_start_rad", 7);
  for (int i = 0; i < 7; ++i) s.robot.q_rad[i] = q[i];
  s.robot.finger_m = robot.NonNegative("finger_m");

  if (root.Has("provenance")) {
    const JsonReader prov = root.Object("provenance");
    s.provenance.generator = prov.String("generator");
    const json& seed = prov.Get("seed");
    if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0)) {
      throw FieldError(source, "provenance.seed", "expected a non-negative integer");
    }
    s.provenance.seed = seed.get<unsigned long long>();
    if (prov.Has("physics_left")) s.provenance.physics_left = ReadPhysicsLeft(prov.Object("physics_left"));
  }
  Validate(s, source, check_placement);
  return s;
}

void Validate(const Scene& s, const std::string& source, bool check_placement) {
  if (s.walls.size() != 4) {
    throw FieldError(source, "walls", "expected 4 walls, got " + std::to_string(s.walls.size()));
  }
  std::set<std::string> names;
  auto unique = [&](const Box& b, const std::string& field) {
    if (b.name.empty()) throw FieldError(source, field + ".name", "must not be empty");
    if (!names.insert(b.name).second) throw FieldError(source, field + ".name", "duplicate name '" + b.name + "'");
  };
  for (size_t i = 0; i < s.walls.size(); ++i) unique(s.walls[i], "walls[" + std::to_string(i) + "]");
  unique(s.plate, "plate");
  // walls and the plate are boxes; a block's shape must be whole
  for (size_t i = 0; i < s.walls.size(); ++i) {
    if (!s.walls[i].is_box()) throw FieldError(source, "walls[" + std::to_string(i) + "].shape", "a wall must be a box");
  }
  if (!s.plate.is_box()) throw FieldError(source, "plate.shape", "the plate must be a box");
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const std::string field = "blocks[" + std::to_string(i) + "].shape";
    const Shape& shape = s.blocks[i].shape;
    if (shape.kind == Shape::Kind::kCylinder && !(shape.radius_m > 0.0 && shape.length_m > 0.0)) {
      throw FieldError(source, field, "a cylinder needs radius_m and length_m > 0");
    }
    if (shape.kind == Shape::Kind::kMesh && (!shape.mesh || shape.mesh_file.empty())) {
      throw FieldError(source, field + ".file", "a mesh object needs its file and the mesh read from it");
    }
  }
  // a block lies in the bin (a pushed block may touch a wall: 5 mm slack) or on the plate
  constexpr double kSlack_m = 0.005;
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const std::string field = "blocks[" + std::to_string(i) + "]";
    const Box& b = s.blocks[i];
    unique(b, field);
    if (!(b.mass_kg > 0.0)) throw FieldError(source, field + ".mass_kg", "a block must have mass > 0");
    if (!check_placement) continue;
    // a box by its centre (as version 1 did); another shape by the middle of its height range
    const auto [bottom_m, top_m] = HeightRange_W(b);
    const double z = b.is_box() ? b.p_WB.z() : 0.5 * (bottom_m + top_m);
    if (z < 0.0 || z > s.bin.wall_height_m + 2.0 * b.size_m.maxCoeff()) {
      throw FieldError(source, field + ".pose.p_m", "height " + std::to_string(z) + " m is not on the bin floor or plate");
    }
    if (!FootprintInsideBin(b, s.bin, kSlack_m) && !FootprintOnPlate(b, s.plate, kSlack_m)) {
      const Eigen::Vector3d& p = b.p_WB;
      throw FieldError(source, field + ".pose.p_m",
                       "block '" + b.name + "' at (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                           ") is outside the bin and not on the plate");
    }
  }
}

Scene LoadScene(const std::filesystem::path& path) {
  return FromJson(ParseJsonFile(path.string()), path.string());
}

void SaveScene(const Scene& scene, const std::filesystem::path& path, bool check_placement) {
  Validate(scene, path.string(), check_placement);
  WriteTextFileAtomic(path, ToJson(scene).dump(2) + "\n");
}

}  // namespace pushtamp::scene
