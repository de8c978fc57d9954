#pragma once

// what a hybrid run reports: one json object, and its files (push images, final scene, contact sheet)
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/hybrid/hybrid_planner.h"

namespace pushtamp::hybrid {

// success, pushes, invalid_pushes, blocks_on_plate, blocks, seconds, status, outcome, observe (truth or
// the estimator's name) with the estimates' count and largest pose errors, the plan, the execution's
// collisions and problems, the pushes
nlohmann::json HybridJson(const HybridPlanner& planner, const std::string& pusher_name);

// dir/push_NN_before.png, push_NN_after.png, final_scene.json (the true scene), contact_sheet.png;
// returns their paths
nlohmann::json WriteHybridFiles(const std::filesystem::path& dir, const HybridPlanner& planner,
                                pusher::PushOracle& oracle, const cv::Mat& start_objects, const std::string& title);

}  // namespace pushtamp::hybrid
