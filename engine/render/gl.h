#pragma once

// the one place that pulls in opengl. functions are linked directly from glvnd's libOpenGL
// (core 3.3 prototypes from the khronos header), which dispatches to whichever vendor owns
// the current context: mesa or nvidia through egl, or the glx context of a glfw window.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#include <string>

namespace pushtamp::render {

// throws pushtamp::Error "<what>: gl error 0x..." if glGetError reports one
void CheckGlError(const std::string& what);

// true if some gl context is current on this thread (glGetString answers)
bool HaveCurrentGlContext();

}  // namespace pushtamp::render
