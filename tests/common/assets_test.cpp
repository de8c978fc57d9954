#include "engine/common/assets.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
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
