#include "engine/common/assets.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/common/installed_roots.h"
#include "tests/support/test_support.h"

namespace pushtamp {
namespace {

namespace fs = std::filesystem;

TEST(Assets, MissingAssetNamesThePath) {
  try {
    AssetPath("no/such/file.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/file.json"), std::string::npos);
  }
}

TEST(Assets, DefaultAssetsExist) { EXPECT_TRUE(fs::exists(AssetPath("robots/panda/panda.urdf"))); }

TEST(Assets, InstalledRootsComeAfterTheEnvironmentAndBeforeTheSourceTree) {
  const char* env = std::getenv("PUSHTAMP_ASSETS");
  const std::string saved = env ? env : "";
  unsetenv("PUSHTAMP_ASSETS");
  const fs::path source_tree = AssetRoot();
  SetInstalledRoots("/opt/p/share/pushtamp/assets", "/opt/p/share/pushtamp/shaders");
  EXPECT_EQ(AssetRoot(), fs::path("/opt/p/share/pushtamp/assets"));
  if (!std::getenv("PUSHTAMP_SHADERS")) {
    EXPECT_EQ(ShaderRoot(), fs::path("/opt/p/share/pushtamp/shaders"));
  }
  setenv("PUSHTAMP_ASSETS", "/elsewhere", 1);
  EXPECT_EQ(AssetRoot(), fs::path("/elsewhere"));
  // none registered: the source tree again
  SetInstalledRoots({}, {});
  unsetenv("PUSHTAMP_ASSETS");
  EXPECT_EQ(AssetRoot(), source_tree);
  if (!saved.empty()) setenv("PUSHTAMP_ASSETS", saved.c_str(), 1);
}

TEST(Assets, AtomicWriteReplacesAndFailedWriteKeepsOldFile) {
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "pushtamp_atomic";
  fs::create_directories(dir);
  const fs::path file = dir / "a.txt";
  WriteTextFileAtomic(file, "first");
  WriteTextFileAtomic(file, "second");
  EXPECT_EQ(ReadTextFile(file), "second");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  // a write into a missing folder fails and names the file
  EXPECT_THROW(WriteTextFileAtomic(dir / "missing" / "b.txt", "x"), Error);
  EXPECT_EQ(ReadTextFile(file), "second");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pushtamp
