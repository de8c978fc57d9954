#pragma once

// drawing over an image of the bin floor in a panel (the object image with the push grid)
#include <Eigen/Core>

#include "ui/studio_state.h"

namespace pushtamp::ui {

// the push grid's lines; with `cells` also the hovered, start and end cells and the arrow
void DrawGridOverlay(const StudioState& state, const ImageOnScreen& image, bool cells);
// a cell filled with a colour
void FillCell(const StudioState& state, const ImageOnScreen& image, const Eigen::Vector2i& cell,
              const Eigen::Vector4f& rgba);
// an arrow between two cells' centres
void DrawPushArrow(const StudioState& state, const ImageOnScreen& image, const Eigen::Vector2i& start,
                   const Eigen::Vector2i& end, const Eigen::Vector4f& rgba, float thickness = 3.0f);

}  // namespace pushtamp::ui
