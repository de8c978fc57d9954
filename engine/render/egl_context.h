#pragma once

#include <memory>
#include <string>

#include "engine/common/error.h"

namespace pushtamp::render {

// thrown when no offscreen opengl 3.3 context can be made (no egl vendor, no device, no
// driver). callers report it and exit non-zero; it is never a crash.
class NoGlContextError : public Error {
 public:
  explicit NoGlContextError(const std::string& message) : Error(message) {}
};

// which egl platform to open
enum class EglPlatform {
  kAuto,         // a hardware egl device if one exists, else mesa's surfaceless platform
  kDevice,       // EGL_EXT_platform_device (a gpu: nvidia or a mesa drm device)
  kSurfaceless,  // EGL_MESA_platform_surfaceless (llvmpipe on a headless machine)
};

struct EglOptions {
  // kAuto also honours $PUSHTAMP_EGL_PLATFORM = auto | device | surfaceless
  EglPlatform platform = EglPlatform::kAuto;
  int device_index = -1;  // kDevice: which enumerated device; -1 = first hardware device
};

// "auto" | "device" | "surfaceless"; throws Error on another word
EglPlatform ParseEglPlatform(const std::string& word);

// a headless opengl 3.3 core context through egl, made current on creation. rendering goes
// to framebuffer objects (render/offscreen_target.h); the context owns only a 1x1 pbuffer
// (or no surface where the driver allows surfaceless contexts).
// context creation is kept apart from drawing: the renderer draws into whatever context is
// current, so a glfw window's context works the same way.
class EglContext {
 public:
  // throws NoGlContextError naming every platform tried and why it failed
  static std::unique_ptr<EglContext> Create(const EglOptions& options = {});
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void MakeCurrent();
  // leave no egl context current on this thread (before making a glx/glfw context current)
  void ReleaseCurrent();
  // e.g. "egl surfaceless (Mesa Project): 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)"
  const std::string& description() const { return description_; }
  // "surfaceless" or "device"
  const std::string& platform() const { return platform_; }
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& renderer() const { return renderer_; }

 private:
  EglContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  void* surface_ = nullptr;
  std::string description_, platform_, renderer_;
};

}  // namespace pushtamp::render
