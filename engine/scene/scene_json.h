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
Scene FromJson(const nlohmann::json& json, const std::string& source);

// checks a scene made in code the same way FromJson checks a file
void Validate(const Scene& scene, const std::string& source);

Scene LoadScene(const std::filesystem::path& path);
// written atomically: a failed save leaves the old file as it was
void SaveScene(const Scene& scene, const std::filesystem::path& path);

}  // namespace pushtamp::scene
