#include "engine/render/gl.h"

#include <cstdio>

#include "engine/common/error.h"

namespace pushtamp::render {

void CheckGlError(const std::string& what) {
  GLenum err = glGetError();
  if (err == GL_NO_ERROR) return;
  // drain the queue so the next check starts clean
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", err);
  throw Error(what + ": gl error " + buf);
}

// glvnd answers null when no context is current, instead of crashing
bool HaveCurrentGlContext() { return glGetString(GL_VERSION) != nullptr; }

}  // namespace pushtamp::render
