#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pushtamp::scene {

// one mesh of a mesh file: bullet takes its convex hull, so a shape that is not convex is
// given as several meshes (an obj file's "o" objects), each convex (docs/objects.md)
struct ConvexPart {
  std::string name;                                   // the mesh's name in the file, may be empty
  std::vector<Eigen::Vector3d> vertices_B;            // metres, in the file's frame
  std::vector<std::array<std::uint32_t, 3>> triangles;  // into vertices_B, counter-clockwise outside
};

// a mesh object's geometry as read from its file: the parts, node transforms applied
struct ShapeMesh {
  std::filesystem::path file;
  std::vector<ConvexPart> parts;
  Eigen::Vector3d min_B = Eigen::Vector3d::Zero(), max_B = Eigen::Vector3d::Zero();  // bounds
};

// every mesh of a file assimp reads (obj, stl, dae, ...) as one part each, in metres. read once
// per file (and again when it changes); throws pushtamp::Error naming the file when it is
// missing, unreadable, holds no triangles, or a part has no volume (all its points in a plane)
// or a coordinate that is not finite
std::shared_ptr<const ShapeMesh> LoadShapeMesh(const std::filesystem::path& file);

// where a scene's mesh path points: an absolute path as it is; a relative one in the folder of
// the scene file `scene_source` if it is there, else under the assets (AssetRoot()). throws
// pushtamp::Error naming the path and every place looked in when it is in neither
std::filesystem::path ResolveMeshFile(const std::string& mesh_file, const std::string& scene_source);

}  // namespace pushtamp::scene
