#pragma once

// what the ui test files share: the scene they load and a folder of this process's own (one
// definition for the whole test executable, so a unity build of its files holds each once)

#include <filesystem>
#include <string>

#include "tests/support/test_support.h"

namespace pushtamp::ui::ui_tests {

// a folder of this process's own, so parallel test runs do not share files
inline std::filesystem::path TempDir() {
  static const std::filesystem::path dir = testing_support::ProcessTempDir("pushtamp_ui_test_");
  return dir;
}

// the studio's test scene
inline const std::string kScene = std::string(PUSHTAMP_TEST_DATA_DIR) + "/data/scene.json";

}  // namespace pushtamp::ui::ui_tests
