#include "engine/render/mesh.h"

#include <cmath>
#include <numbers>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/common/error.h"

namespace pushtamp::render {

Eigen::Vector3f MeshData::MinCorner() const {
  if (positions_M.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f m = positions_M.front();
  for (const auto& p : positions_M) m = m.cwiseMin(p);
  return m;
}

Eigen::Vector3f MeshData::MaxCorner() const {
  if (positions_M.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f m = positions_M.front();
  for (const auto& p : positions_M) m = m.cwiseMax(p);
  return m;
}

MeshData MakeBoxMesh(const Eigen::Vector3f& size_m) {
  MeshData mesh;
  const Eigen::Vector3f h = 0.5f * size_m;
  // one quad per face: normal axis, sign; corners counter-clockwise seen from outside
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      const auto base = static_cast<std::uint32_t>(mesh.positions_M.size());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        // swap the in-plane order on the negative face so winding stays outward
        p[a] = c[0] * h[a];
        p[b] = (sign > 0 ? c[1] : -c[1]) * h[b];
        mesh.positions_M.push_back(p);
        mesh.normals_M.push_back(n);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
    }
  }
  return mesh;
}

MeshData MakeCylinderMesh(float radius_m, float length_m, int segments) {
  if (segments < 3) segments = 3;
  MeshData mesh;
  const float hz = 0.5f * length_m;
  const float two_pi = 2.0f * std::numbers::pi_v<float>;
  // side: a ring of vertices at each end with radial normals
  for (int i = 0; i <= segments; ++i) {
    const float t = two_pi * i / segments;
    const Eigen::Vector3f n(std::cos(t), std::sin(t), 0.0f);
    mesh.positions_M.emplace_back(radius_m * n.x(), radius_m * n.y(), -hz);
    mesh.normals_M.push_back(n);
    mesh.positions_M.emplace_back(radius_m * n.x(), radius_m * n.y(), hz);
    mesh.normals_M.push_back(n);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    for (std::uint32_t k : {b0, b1, t1, b0, t1, t0}) mesh.indices.push_back(k);
  }
  // caps: a centre vertex and a ring with axial normals
  for (int sign : {-1, 1}) {
    const auto centre = static_cast<std::uint32_t>(mesh.positions_M.size());
    const Eigen::Vector3f n(0.0f, 0.0f, static_cast<float>(sign));
    mesh.positions_M.emplace_back(0.0f, 0.0f, sign * hz);
    mesh.normals_M.push_back(n);
    for (int i = 0; i < segments; ++i) {
      const float t = two_pi * i / segments;
      mesh.positions_M.emplace_back(radius_m * std::cos(t), radius_m * std::sin(t), sign * hz);
      mesh.normals_M.push_back(n);
    }
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % segments;
      if (sign > 0) {
        for (std::uint32_t k : {centre, a, b}) mesh.indices.push_back(k);
      } else {
        for (std::uint32_t k : {centre, b, a}) mesh.indices.push_back(k);
      }
    }
  }
  return mesh;
}

MeshData MakeSphereMesh(float radius_m, int rings, int segments) {
  if (rings < 2) rings = 2;
  if (segments < 3) segments = 3;
  MeshData mesh;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float phi = pi * r / rings;  // from +z down to -z
    for (int s = 0; s <= segments; ++s) {
      const float t = 2.0f * pi * s / segments;
      const Eigen::Vector3f n(std::sin(phi) * std::cos(t), std::sin(phi) * std::sin(t), std::cos(phi));
      mesh.positions_M.push_back(radius_m * n);
      mesh.normals_M.push_back(n);
    }
  }
  const int row = segments + 1;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = r * row + s, b = a + 1, c = a + row, d = c + 1;
      for (std::uint32_t k : {a, c, d, a, d, b}) mesh.indices.push_back(k);
    }
  }
  return mesh;
}

namespace {

void AppendNode(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
                const Eigen::Vector3f& scale, MeshData* out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  aiMatrix3x3 R(X);
  R.Inverse().Transpose();  // normal matrix
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(out->positions_M.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X * mesh->mVertices[v];
      out->positions_M.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
      if (mesh->HasNormals()) {
        const aiVector3D q = R * mesh->mNormals[v];
        // a non-uniform scale bends normals by its inverse
        n = Eigen::Vector3f(q.x / scale.x(), q.y / scale.y(), q.z / scale.z());
        if (n.norm() > 0.0f) n.normalize();
      }
      out->normals_M.push_back(n);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (int k = 0; k < 3; ++k) out->indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) AppendNode(scene, node->mChildren[c], X, scale, out);
}

}  // namespace

MeshData LoadMeshFile(const std::filesystem::path& path, const Eigen::Vector3f& scale) {
  if (!std::filesystem::exists(path)) throw FileError(path.string(), "mesh file not found");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                         aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw FileError(path.string(), std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  MeshData out;
  AppendNode(scene, scene->mRootNode, aiMatrix4x4(), scale, &out);
  if (out.indices.empty()) throw FileError(path.string(), "mesh file holds no triangles");
  // a mirroring scale turns the winding inside out
  if (scale.x() * scale.y() * scale.z() < 0.0f) {
    for (size_t i = 0; i + 2 < out.indices.size(); i += 3) std::swap(out.indices[i + 1], out.indices[i + 2]);
  }
  return out;
}

}  // namespace pushtamp::render
