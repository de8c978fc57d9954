#pragma once

// the pictures of one hybrid run: each push as before / after object images with its arrow, and
// a contact sheet (the observation before the first push and after each push, then the final scene)
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/perception/observation.h"
#include "engine/push/push_config.h"
#include "engine/pusher/push_episode.h"

namespace pushtamp::hybrid {

// an object image (CV_8U 0 / 1) enlarged to rgb, with the push drawn (green valid, red invalid)
cv::Mat PushPanel(const cv::Mat& objects, const perception::GridSpec& grid, const push::PushGrid& push_grid,
                  const pusher::EpisodePush* push, const std::string& caption, int scale = 3);

// the panels side by side in rows of `per_row`, then the final overview, captioned
cv::Mat ContactSheet(const cv::Mat& start_objects, const std::vector<pusher::EpisodePush>& pushes,
                     const perception::GridSpec& grid, const push::PushGrid& push_grid, const cv::Mat& final_view,
                     const std::string& title, int per_row = 4);

}  // namespace pushtamp::hybrid
