#include "engine/render/mesh.h"

#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::render {
namespace {

// every triangle's face normal agrees with its vertex normals (outward, ccw winding)
void ExpectOutwardWinding(const MeshData& mesh) {
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  ASSERT_EQ(mesh.positions_M.size(), mesh.normals_M.size());
  for (size_t i = 0; i < mesh.indices.size(); i += 3) {
    const Eigen::Vector3f a = mesh.positions_M[mesh.indices[i]], b = mesh.positions_M[mesh.indices[i + 1]],
                          c = mesh.positions_M[mesh.indices[i + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-8f) continue;  // degenerate triangles at sphere poles
    const Eigen::Vector3f vn = mesh.normals_M[mesh.indices[i]] + mesh.normals_M[mesh.indices[i + 1]] +
                               mesh.normals_M[mesh.indices[i + 2]];
    EXPECT_GT(n.dot(vn), 0.0f) << "triangle " << i / 3;
  }
}

// the signed volume of a closed mesh (divergence theorem)
double Volume(const MeshData& mesh) {
  double v = 0.0;
  for (size_t i = 0; i < mesh.indices.size(); i += 3) {
    const Eigen::Vector3d a = mesh.positions_M[mesh.indices[i]].cast<double>(),
                          b = mesh.positions_M[mesh.indices[i + 1]].cast<double>(),
                          c = mesh.positions_M[mesh.indices[i + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(Mesh, BoxHasTwelveOutwardTrianglesAndItsVolume) {
  const MeshData box = MakeBoxMesh({0.05f, 0.1f, 0.2f});
  EXPECT_EQ(box.num_triangles(), 12);
  ExpectOutwardWinding(box);
  EXPECT_NEAR(Volume(box), 0.05 * 0.1 * 0.2, 1e-9);
  EXPECT_TRUE(box.MinCorner().isApprox(Eigen::Vector3f(-0.025f, -0.05f, -0.1f)));
  EXPECT_TRUE(box.MaxCorner().isApprox(Eigen::Vector3f(0.025f, 0.05f, 0.1f)));
}

TEST(Mesh, CylinderAndSphereAreClosedAndOutward) {
  const MeshData cyl = MakeCylinderMesh(0.1f, 0.3f, 64);
  ExpectOutwardWinding(cyl);
  // an inscribed 64-gon prism: within 0.2 % of pi r^2 h
  EXPECT_NEAR(Volume(cyl), 3.14159265 * 0.01 * 0.3, 0.002 * 3.14159265 * 0.01 * 0.3);
  EXPECT_NEAR(cyl.MaxCorner().z(), 0.15f, 1e-6f);
  const MeshData sphere = MakeSphereMesh(0.2f, 32, 64);
  ExpectOutwardWinding(sphere);
  EXPECT_NEAR(Volume(sphere), 4.0 / 3.0 * 3.14159265 * 0.008, 0.01 * 4.0 / 3.0 * 3.14159265 * 0.008);
}

TEST(Mesh, AssimpLoadsAnObjFileWithScale) {
  const auto dir = ::pushtamp::testing_support::TestTempDir() / "pushtamp_mesh_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "tet.obj";
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
           "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  const MeshData mesh = LoadMeshFile(path, {2.0f, 2.0f, 2.0f});
  EXPECT_EQ(mesh.num_triangles(), 4);
  EXPECT_NEAR(Volume(mesh), 8.0 / 6.0, 1e-6);
  EXPECT_TRUE(mesh.MaxCorner().isApprox(Eigen::Vector3f(2, 2, 2)));
  // a mirroring scale keeps the mesh outward
  EXPECT_NEAR(Volume(LoadMeshFile(path, {-1.0f, 1.0f, 1.0f})), 1.0 / 6.0, 1e-6);
}

TEST(Mesh, MissingOrBrokenMeshFileNamesTheFile) {
  try {
    LoadMeshFile("/nonexistent/arm.stl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.stl"), std::string::npos);
  }
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_mesh_test_broken.stl";
  {
    std::ofstream out(path);
    out << "solid x\n this is not an stl\n";
  }
  try {
    LoadMeshFile(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushtamp::render
