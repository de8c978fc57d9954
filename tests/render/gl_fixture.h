#pragma once

// one offscreen context and renderer for every gl test in a binary (llvmpipe setup is slow)
#include <memory>

#include "engine/render/egl_context.h"
#include "engine/render/renderer.h"

namespace pushtamp::render::testing {

inline EglContext& SharedContext() {
  static std::unique_ptr<EglContext> context = EglContext::Create();
  context->MakeCurrent();
  return *context;
}

inline Renderer& SharedRenderer() {
  SharedContext();
  static Renderer renderer;
  return renderer;
}

}  // namespace pushtamp::render::testing
