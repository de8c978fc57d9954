#include "engine/scene/object_set.h"

#include <set>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/scene/shape_mesh.h"

namespace pushtamp::scene {

namespace {

// a scene names a mesh under the assets by its path there, any other by its full path
std::string SceneMeshName(const std::filesystem::path& file) {
  const std::filesystem::path full = std::filesystem::absolute(file).lexically_normal();
  const std::filesystem::path root = std::filesystem::absolute(AssetRoot()).lexically_normal();
  const std::filesystem::path rel = full.lexically_relative(root);
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return full.string();
}

ObjectSpec ReadObjectSpec(const JsonReader& r, const std::filesystem::path& index_file) {
  ObjectSpec o;
  o.name = r.String("name");
  const std::string kind = r.String("kind");
  const Eigen::VectorXd size = r.Numbers("size_m", 3);
  if ((size.array() <= 0.0).any()) throw FieldError(r.source(), r.Child("size_m"), "every size must be > 0");
  o.size_m = size;
  o.mass_kg = r.Positive("mass_kg");
  o.friction = r.NonNegative("friction");
  if (kind == "box") {
    o.kind = Shape::Kind::kBox;
  } else if (kind == "cylinder") {
    o.kind = Shape::Kind::kCylinder;
    o.radius_m = r.Positive("radius_m");
    o.length_m = r.Positive("length_m");
    const Eigen::Vector3d bounds(2.0 * o.radius_m, 2.0 * o.radius_m, o.length_m);
    if ((bounds - o.size_m).cwiseAbs().maxCoeff() > 1e-6) {
      throw FieldError(r.source(), r.Child("size_m"), "a cylinder's size_m must be [2 radius, 2 radius, length]");
    }
  } else if (kind == "mesh") {
    o.kind = Shape::Kind::kMesh;
    const std::filesystem::path file = index_file.parent_path() / r.String("file");
    std::shared_ptr<const ShapeMesh> mesh;
    try {
      mesh = LoadShapeMesh(file);
    } catch (const Error& e) {
      throw FieldError(r.source(), r.Child("file"), e.what());
    }
    o.mesh_file = SceneMeshName(file);
    o.convex_parts = static_cast<int>(r.Integer("convex_parts"));
    if (o.convex_parts != static_cast<int>(mesh->parts.size())) {
      throw FieldError(r.source(), r.Child("convex_parts"),
                       std::to_string(o.convex_parts) + " in the index, " + std::to_string(mesh->parts.size()) +
                           " in " + file.string());
    }
    if ((Eigen::Vector3d(mesh->max_B - mesh->min_B) - o.size_m).cwiseAbs().maxCoeff() > 1e-6) {
      throw FieldError(r.source(), r.Child("size_m"), "differs from the bounding box of " + file.string());
    }
  } else {
    throw FieldError(r.source(), r.Child("kind"), "unknown kind '" + kind + "' (box, cylinder or mesh)");
  }
  return o;
}

}  // namespace

const ObjectSpec& ObjectSet::Find(const std::string& name) const {
  std::string known;
  for (const ObjectSpec& o : objects) {
    if (o.name == name) return o;
    known += (known.empty() ? "" : ", ") + o.name;
  }
  throw Error(file.string() + ": no object named '" + name + "' (the set holds " + known + ")");
}

ObjectSet LoadObjectSet(const std::filesystem::path& index_file) {
  const std::string source = index_file.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader root(j, "", source);
  if (root.Integer("schema_version") != 1) throw FieldError(source, "schema_version", "unknown version (this build reads 1)");
  ObjectSet set;
  set.file = index_file;
  const nlohmann::json& array = root.Array("objects");
  std::set<std::string> names;
  for (size_t i = 0; i < array.size(); ++i) {
    const std::string field = "objects[" + std::to_string(i) + "]";
    if (!array[i].is_object()) throw FieldError(source, field, "expected an object");
    ObjectSpec o = ReadObjectSpec(JsonReader(array[i], field, source), index_file);
    if (!names.insert(o.name).second) throw FieldError(source, field + ".name", "duplicate name '" + o.name + "'");
    set.objects.push_back(std::move(o));
  }
  if (set.objects.empty()) throw FieldError(source, "objects", "the set holds no object");
  return set;
}

ObjectSet DefaultObjectSet() { return LoadObjectSet(AssetPath("objects/index.json")); }

Box MakeObject(const ObjectSpec& spec, const std::string& name, const Eigen::Isometry3d& X_WB) {
  Box b;
  b.name = name;
  b.mass_kg = spec.mass_kg;
  b.friction = spec.friction;
  b.set_X_WB(X_WB);
  switch (spec.kind) {
    case Shape::Kind::kBox: b.size_m = spec.size_m; break;
    case Shape::Kind::kCylinder: SetCylinder(b, spec.radius_m, spec.length_m); break;
    case Shape::Kind::kMesh: SetMesh(b, spec.mesh_file, LoadShapeMesh(ResolveMeshFile(spec.mesh_file, ""))); break;
  }
  return b;
}

}  // namespace pushtamp::scene
