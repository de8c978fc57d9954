#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace pushtamp::render {

// an indexed triangle mesh on the cpu, in its own frame M, metres; counter-clockwise
// triangles seen from outside, one normal per vertex
struct MeshData {
  std::vector<Eigen::Vector3f> positions_M;
  std::vector<Eigen::Vector3f> normals_M;
  std::vector<std::uint32_t> indices;  // 3 per triangle

  int num_triangles() const { return static_cast<int>(indices.size() / 3); }
  // axis-aligned bounds; zero if empty
  Eigen::Vector3f MinCorner() const;
  Eigen::Vector3f MaxCorner() const;
};

// a box centred on the origin with the given full edge lengths (flat faces, 24 vertices)
MeshData MakeBoxMesh(const Eigen::Vector3f& size_m);
// a capped cylinder along z, centred on the origin
MeshData MakeCylinderMesh(float radius_m, float length_m, int segments = 32);
// a uv sphere centred on the origin
MeshData MakeSphereMesh(float radius_m, int rings = 16, int segments = 32);

// every mesh in a file assimp reads (stl, obj, dae, ...), node transforms applied and merged
// into one mesh, vertices scaled per axis. throws pushtamp::Error naming the file.
MeshData LoadMeshFile(const std::filesystem::path& path,
                      const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());

}  // namespace pushtamp::render
