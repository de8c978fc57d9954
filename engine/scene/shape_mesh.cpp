#include "engine/scene/shape_mesh.h"

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"

namespace pushtamp::scene {

namespace {

// appends each mesh under a node as one part, the node transforms applied
void AppendShapeParts(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, ShapeMesh* out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    ConvexPart part;
    part.name = mesh->mName.length > 0 ? mesh->mName.C_Str() : node->mName.C_Str();
    // one vertex per position (a file's vertices differ by their normals at a sharp edge)
    std::map<std::array<float, 3>, std::uint32_t> index_of;
    std::vector<std::uint32_t> remap(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X * mesh->mVertices[v];
      const auto [it, added] =
          index_of.emplace(std::array<float, 3>{p.x, p.y, p.z}, static_cast<std::uint32_t>(part.vertices_B.size()));
      if (added) part.vertices_B.emplace_back(p.x, p.y, p.z);
      remap[v] = it->second;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) throw Error("a face points at a vertex that is not there");
      }
      part.triangles.push_back({remap[face.mIndices[0]], remap[face.mIndices[1]], remap[face.mIndices[2]]});
    }
    if (!part.triangles.empty()) out->parts.push_back(std::move(part));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) AppendShapeParts(scene, node->mChildren[c], X, out);
}

// true when the points span a volume (not all on one plane, within 1e-7 m)
bool SpansVolume(const std::vector<Eigen::Vector3d>& p) {
  if (p.size() < 4) return false;
  size_t far = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    if ((p[i] - p[0]).norm() > (p[far] - p[0]).norm()) far = i;
  }
  const Eigen::Vector3d u = p[far] - p[0];
  if (u.norm() < 1e-7) return false;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : p) {
    const Eigen::Vector3d c = u.cross(q - p[0]);
    if (c.norm() > n.norm()) n = c;
  }
  if (n.norm() < 1e-7 * u.norm()) return false;
  n.normalize();
  for (const Eigen::Vector3d& q : p) {
    if (std::abs(n.dot(q - p[0])) > 1e-7) return true;
  }
  return false;
}

ShapeMesh ReadShapeMesh(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw FileError(file.string(), std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  ShapeMesh out;
  out.file = file;
  try {
    AppendShapeParts(scene, scene->mRootNode, aiMatrix4x4(), &out);
  } catch (const Error& e) {
    throw FileError(file.string(), e.what());
  }
  if (out.parts.empty()) throw FileError(file.string(), "mesh file holds no triangles");
  out.min_B = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  out.max_B = -out.min_B;
  for (size_t i = 0; i < out.parts.size(); ++i) {
    const ConvexPart& part = out.parts[i];
    const std::string which = "mesh " + std::to_string(i) + (part.name.empty() ? "" : " ('" + part.name + "')");
    for (const Eigen::Vector3d& v : part.vertices_B) {
      if (!v.allFinite()) throw FileError(file.string(), which + " has a coordinate that is not a finite number");
      out.min_B = out.min_B.cwiseMin(v);
      out.max_B = out.max_B.cwiseMax(v);
    }
    if (!SpansVolume(part.vertices_B)) throw FileError(file.string(), which + " has no volume (its points lie in a plane)");
  }
  return out;
}

}  // namespace

std::shared_ptr<const ShapeMesh> LoadShapeMesh(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw FileError(file.string(), "mesh file not found");
  // read again when the file changed (its size or time)
  const auto size = std::filesystem::file_size(file, ec);
  const auto time = std::filesystem::last_write_time(file, ec).time_since_epoch().count();
  const std::string key = std::filesystem::absolute(file).lexically_normal().string() + "|" + std::to_string(size) +
                          "|" + std::to_string(time);
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ShapeMesh>> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  auto mesh = std::make_shared<const ShapeMesh>(ReadShapeMesh(file));
  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(mesh)).first->second;
}

std::filesystem::path ResolveMeshFile(const std::string& mesh_file, const std::string& scene_source) {
  const std::filesystem::path p(mesh_file);
  if (mesh_file.empty()) throw Error("mesh file: the path is empty");
  if (p.is_absolute()) return p;
  std::error_code ec;
  std::string looked;
  if (!scene_source.empty() && std::filesystem::is_regular_file(scene_source, ec)) {
    const std::filesystem::path beside = std::filesystem::path(scene_source).parent_path() / p;
    if (std::filesystem::exists(beside, ec)) return beside;
    looked = beside.string() + ", ";
  }
  const std::filesystem::path asset = AssetRoot() / p;
  if (std::filesystem::exists(asset, ec)) return asset;
  throw Error("mesh file '" + mesh_file + "' not found (looked for " + looked + asset.string() + ")");
}

}  // namespace pushtamp::scene
