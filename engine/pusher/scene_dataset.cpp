#include "engine/pusher/scene_dataset.h"

#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::pusher {

std::vector<DatasetScene> LoadSceneDataset(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), "cannot read the scene dataset (missing file?)");
  std::vector<DatasetScene> scenes;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    DatasetScene d;
    d.source = path.string() + ":" + std::to_string(number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
      if (!j.is_object()) throw FileError(path.string(), "malformed dataset line: expected a json object", number);
      for (const char* field : {"seed", "scene"}) {
        if (!j.contains(field)) {
          throw FileError(path.string(), std::string("malformed dataset line: no field '") + field + "'", number);
        }
      }
      // integers checked before nlohmann's casts (a float beyond the type's range does not convert)
      if (!j.at("seed").is_number_unsigned()) {
        throw FileError(path.string(), "malformed dataset line: field 'seed': expected an integer >= 0", number);
      }
      d.seed = j.at("seed").get<std::uint64_t>();
      d.generator = j.value("generator", "");
      if (j.contains("blocks")) {
        const nlohmann::json& b = j.at("blocks");
        if (!b.is_number_integer() || b.get<long long>() < 0 || b.get<long long>() > 1000) {
          throw FileError(path.string(), "malformed dataset line: field 'blocks': expected an integer 0 .. 1000", number);
        }
        d.blocks = b.get<int>();
      }
      d.status = j.value("status", "");
    } catch (const nlohmann::json::exception& e) {
      throw FileError(path.string(), std::string("malformed dataset line: ") + e.what(), number);
    }
    // the scene's own errors name file:line and the field
    d.scene = scene::FromJson(j.at("scene"), d.source);
    scenes.push_back(std::move(d));
  }
  return scenes;
}

std::vector<DatasetScene> LoadSceneDatasets(const std::vector<std::string>& paths) {
  std::vector<DatasetScene> all;
  std::map<std::pair<std::string, std::uint64_t>, std::string> seen;
  for (const std::string& p : paths) {
    for (DatasetScene& d : LoadSceneDataset(p)) {
      const auto key = std::make_pair(d.generator, d.seed);
      const auto [it, fresh] = seen.emplace(key, d.source);
      if (!fresh) {
        throw Error(d.source + ": scene '" + d.generator + "' seed " + std::to_string(d.seed) + " is also at " +
                    it->second);
      }
      all.push_back(std::move(d));
    }
  }
  if (all.empty()) {
    std::string files;
    for (const std::string& p : paths) files += (files.empty() ? "" : ", ") + p;
    throw Error("scene datasets hold no scene: " + (files.empty() ? std::string("(no file given)") : files));
  }
  return all;
}

}  // namespace pushtamp::pusher
