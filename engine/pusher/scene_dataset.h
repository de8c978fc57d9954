#pragma once

// the pusher's start scenes: json lines written by `pushtamp dataset` (one unsolvable scene a line)
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace pushtamp::pusher {

struct DatasetScene {
  std::uint64_t seed = 0;
  std::string generator;
  int blocks = 0;
  std::string status;  // the solver's verdict when the dataset was made
  scene::Scene scene;
  std::string source;  // file:line, for messages
};

// every line of a dataset file; a malformed line throws pushtamp::Error naming the file and line
std::vector<DatasetScene> LoadSceneDataset(const std::filesystem::path& path);

// the scenes of several files, in file order; throws when two scenes share (generator, seed)
// across files or the result is empty
std::vector<DatasetScene> LoadSceneDatasets(const std::vector<std::string>& paths);

}  // namespace pushtamp::pusher
