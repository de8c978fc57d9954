#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "engine/render/egl_context.h"
#include "ui/gl_texture.h"

struct ImGuiContext;

namespace pushtamp::ui {

class Studio;

// the studio without a window: an egl offscreen context (render::EglContext: a gpu device or
// mesa's surfaceless llvmpipe), imgui with only its opengl3 backend, and inputs fed into
// ImGuiIO by the caller (scripts). the ui is drawn into a framebuffer the size of the display.
// create this first, then the Studio (it needs the context), and destroy the Studio first.
class HeadlessDriver {
 public:
  // throws render::NoGlContextError when no offscreen opengl 3.3 context can be made
  HeadlessDriver(int width_px, int height_px, const render::EglOptions& egl = {});
  ~HeadlessDriver();
  HeadlessDriver(const HeadlessDriver&) = delete;
  HeadlessDriver& operator=(const HeadlessDriver&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  const render::EglContext& context() const { return *context_; }

  // input for the next frame, in display pixels (y down); button 0 left, 1 right, 2 middle;
  // keys are ui/keys.h indices
  void MoveMouse(float x, float y);
  void SetMouseButton(int button, bool down);
  void Wheel(float delta);
  void SetKey(int key, bool down);
  void SetCtrl(bool down);
  void SetShift(bool down);

  // one frame at a fixed dt (1/60 s): NewFrame, studio.Frame, Render, draw the ui. like a swap
  // chain of two buffers, it returns once the frame before it has been drawn: at most one frame
  // is in flight, so llvmpipe never queues a backlog of frames that a later glFinish, read-back
  // or frame would wait for (a loop of unsynchronised frames queued seconds of work)
  void RunFrame(Studio& studio);
  int frames() const { return frames_; }
  // the last frame, rgb, row 0 at the top
  cv::Mat Screenshot() const;

 private:
  int width_px_, height_px_;
  std::unique_ptr<render::EglContext> context_;
  ImGuiContext* imgui_ = nullptr;
  std::unique_ptr<ColorTarget> screen_;
  float pending_wheel_ = 0.0f;
  int frames_ = 0;
  void* frame_fence_ = nullptr;  // GLsync of the last frame, waited for at the end of the next
  void WaitForLastFrame();
};

}  // namespace pushtamp::ui
