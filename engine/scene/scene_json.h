#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/scene/scene.h"

namespace pushtamp::scene {

// scene <-> json. poses are {"p_m": [x, y, z], "q_wxyz": [w, x, y, z]}; doubles round-trip exactly.
nlohmann::json ToJson(const Scene& scene);

// strict: every field must be present with the right type, the schema version known, and every
// block inside the bin or on the plate. errors name `source` and the field, e.g.
// "s.json: field 'blocks[2].pose.p_m': expected an array of 3 numbers"
// check_placement false: blocks may lie anywhere (a scene the robot is changing, as a
// teleoperation snapshot records it, with a cube in the hand); everything else is checked the same
Scene FromJson(const nlohmann::json& json, const std::string& source, bool check_placement = true);

// checks a scene made in code the same way FromJson checks a file
void Validate(const Scene& scene, const std::string& source, bool check_placement = true);

Scene LoadScene(const std::filesystem::path& path);
// written atomically: a failed save leaves the old file as it was. check_placement false: cubes
// may lie anywhere (what an execution left, a cube fallen off the plate included)
void SaveScene(const Scene& scene, const std::filesystem::path& path, bool check_placement = true);

}  // namespace pushtamp::scene
