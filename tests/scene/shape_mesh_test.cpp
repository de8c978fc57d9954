#include "engine/scene/shape_mesh.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::scene {
namespace {

namespace fs = std::filesystem;

std::string MeshLoadError(const fs::path& p) {
  try {
    LoadShapeMesh(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

fs::path WriteMeshText(const std::string& name, const std::string& text) {
  const fs::path p = ::pushtamp::testing_support::TestTempDir() / name;
  std::ofstream(p) << text;
  return p;
}

TEST(ShapeMesh, TheBowlHasManyConvexPartsAndTheWedgeOne) {
  const auto bowl = LoadShapeMesh(AssetPath("objects/bowl.obj"));
  EXPECT_EQ(bowl->parts.size(), 17u);  // a floor and 16 wall segments
  for (const ConvexPart& p : bowl->parts) EXPECT_EQ(p.vertices_B.size(), p.name.find("part0") != std::string::npos ? 32u : 8u) << p.name;
  EXPECT_NEAR(bowl->max_B.z() - bowl->min_B.z(), 0.03, 1e-6);  // assimp reads floats
  EXPECT_NEAR(bowl->max_B.x() - bowl->min_B.x(), 0.07, 1e-6);
  const auto wedge = LoadShapeMesh(AssetPath("objects/wedge.obj"));
  ASSERT_EQ(wedge->parts.size(), 1u);
  EXPECT_EQ(wedge->parts[0].vertices_B.size(), 6u);
  EXPECT_EQ(wedge->parts[0].triangles.size(), 8u);
  // read once: the same file gives the same mesh
  EXPECT_EQ(LoadShapeMesh(AssetPath("objects/wedge.obj")).get(), wedge.get());
}

TEST(ShapeMesh, AnStlFileIsOnePart) {
  // a tetrahedron, 2 cm edges along the axes
  const fs::path p = WriteMeshText("tetra.stl",
                           "solid t\n"
                           "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 0.02 0\nvertex 0.02 0 0\nendloop\nendfacet\n"
                           "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 0.02 0 0\nvertex 0 0 0.02\nendloop\nendfacet\n"
                           "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.02\nvertex 0 0.02 0\nendloop\nendfacet\n"
                           "facet normal 1 1 1\nouter loop\nvertex 0.02 0 0\nvertex 0 0.02 0\nvertex 0 0 0.02\nendloop\nendfacet\n"
                           "endsolid t\n");
  const auto m = LoadShapeMesh(p);
  ASSERT_EQ(m->parts.size(), 1u);
  EXPECT_EQ(m->parts[0].triangles.size(), 4u);
  EXPECT_NEAR(m->max_B.x(), 0.02, 1e-6);
  EXPECT_NEAR(m->min_B.z(), 0.0, 1e-6);
}

TEST(ShapeMesh, AMissingFileIsNamed) {
  const fs::path p = ::pushtamp::testing_support::TestTempDir() / "no_such_mesh.obj";
  EXPECT_EQ(MeshLoadError(p), p.string() + ": mesh file not found");
}

TEST(ShapeMesh, AMalformedFileIsNamed) {
  // faces pointing at vertices that are not there
  const fs::path bad = WriteMeshText("bad_faces.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\nf 3 4 5\n");
  const std::string e = MeshLoadError(bad);
  EXPECT_EQ(e.rfind(bad.string() + ": ", 0), 0u) << e;
  // not a mesh at all
  const fs::path text = WriteMeshText("words.stl", "these are words, not a mesh\n");
  const std::string t = MeshLoadError(text);
  EXPECT_EQ(t.rfind(text.string() + ": ", 0), 0u) << t;
  // a flat part: every point on one plane
  const fs::path flat = WriteMeshText("flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  EXPECT_EQ(MeshLoadError(flat), flat.string() + ": mesh 0 ('defaultobject') has no volume (its points lie in a plane)");
}

TEST(ShapeMesh, ARelativePathIsFoundBesideTheSceneFileThenUnderTheAssets) {
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "scene_dir";
  fs::create_directories(dir);
  const fs::path scene_file = dir / "s.json";
  std::ofstream(scene_file) << "{}";
  std::ofstream(dir / "mine.obj") << "v 0 0 0\n";
  EXPECT_EQ(ResolveMeshFile("mine.obj", scene_file.string()), dir / "mine.obj");
  EXPECT_EQ(ResolveMeshFile("objects/bowl.obj", scene_file.string()), AssetRoot() / "objects/bowl.obj");
  EXPECT_EQ(ResolveMeshFile("objects/bowl.obj", "a bag, not a file"), AssetRoot() / "objects/bowl.obj");
  try {
    ResolveMeshFile("nowhere.obj", scene_file.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'nowhere.obj' not found"), std::string::npos) << m;
    EXPECT_NE(m.find((dir / "nowhere.obj").string()), std::string::npos) << m;
    EXPECT_NE(m.find((AssetRoot() / "nowhere.obj").string()), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace pushtamp::scene
