#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/render/camera.h"
#include "engine/render/renderer.h"

namespace pushtamp::ui {

// a 2d rgba8 texture for imgui::Image; needs a current gl context for its whole life
class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  // uploads an image (row 0 at the top): CV_8U binary 0/1 (shown as black/white), CV_8U grey,
  // or CV_8UC3 rgb. nearest filtering so pixels stay crisp when zoomed.
  void Upload(const cv::Mat& image);
  void Clear();
  bool empty() const { return id_ == 0; }
  unsigned id() const { return id_; }
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(id_)); }

 private:
  unsigned id_ = 0;
  int width_px_ = 0, height_px_ = 0;
};

// a framebuffer with an rgba8 colour texture (sampled by imgui) and a depth buffer: the 3d view
// is drawn here by render::Renderer, and the headless driver draws the whole ui into one.
// render::OffscreenTarget keeps colour in a renderbuffer for read-back; this one is for display.
class ColorTarget {
 public:
  ColorTarget(int width_px, int height_px);
  ~ColorTarget();
  ColorTarget(const ColorTarget&) = delete;
  ColorTarget& operator=(const ColorTarget&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  unsigned texture() const { return color_; }
  unsigned framebuffer() const { return fbo_; }
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(color_)); }

  // binds the framebuffer, sets the viewport, clears colour and depth
  void BindAndClear(const Eigen::Vector4f& rgba);
  // rgb, row 0 at the top
  cv::Mat ReadRgb() const;

 private:
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_px_ = 0, height_px_ = 0;
};

}  // namespace pushtamp::ui
