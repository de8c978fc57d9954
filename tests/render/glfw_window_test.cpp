// the same renderer drawing into a glfw window's default framebuffer (the workstation's path).
// needs a display: scripts/test runs GlfwWindow.* under xvfb-run; by hand
//   xvfb-run -a ./build/tests/render/test_render --gtest_filter='GlfwWindow*'
// without a display it does not run and says so (with CI set it fails).
#include <cstdlib>
#include <string>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "engine/render/gl.h"
#include "engine/render/renderer.h"
#include "tests/render/gl_fixture.h"

namespace pushtamp::render {
namespace {

std::vector<DrawItem> Items(Renderer& r) {
  DrawItem floor;
  floor.mesh = r.unit_box();
  floor.X_WM = Eigen::Translation3d(0.5, 0.0, -0.005) * Eigen::Isometry3d::Identity();
  floor.scale_M = Eigen::Vector3f(1.0f, 1.0f, 0.01f);
  floor.rgba = {0.5f, 0.5f, 0.5f, 1.0f};
  DrawItem cube;
  cube.mesh = r.unit_cylinder();
  cube.X_WM = Eigen::Translation3d(0.5, 0.05, 0.04) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX());
  cube.scale_M = Eigen::Vector3f(0.03f, 0.03f, 0.08f);
  cube.rgba = {0.8f, 0.3f, 0.2f, 1.0f};
  return {floor, cube};
}

TEST(GlfwWindow, RendererDrawsIntoAWindowLikeIntoAnFbo) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    const char* ci = std::getenv("CI");
    if (ci && (std::string(ci) == "1" || std::string(ci) == "true")) FAIL() << "no display in ci: run under xvfb-run";
    GTEST_SKIP() << "NOT RUN: no display (scripts/test runs GlfwWindow.* under xvfb-run)";
  }
  const int W = 96, H = 64;
  const Camera camera = Camera::Perspective(W, H, 1.0, 0.05, 2.0, LookAt({0.8, -0.3, 0.4}, {0.5, 0.0, 0.0}, {0, 0, 1}));
  // offscreen reference
  Frame reference;
  {
    Renderer& r = testing::SharedRenderer();
    std::unique_ptr<OffscreenTarget> target;
    reference = RenderFrame(r, &target, Items(r), camera, {1, 1, 1}, {}, FrameParts{true, false, false});
  }
  testing::SharedContext().ReleaseCurrent();
  ASSERT_TRUE(glfwInit()) << "glfw could not start";
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window = glfwCreateWindow(W, H, "pushtamp test", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    testing::SharedContext();
    const char* display = std::getenv("DISPLAY");
    FAIL() << "no gl 3.3 core window on display " << (display ? display : "(wayland)");
  }
  glfwMakeContextCurrent(window);
  std::vector<std::uint8_t> rgb(static_cast<size_t>(W) * H * 3);
  {
    Renderer r;  // its own meshes: gl objects belong to one context
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    ASSERT_EQ(fw, W);
    Renderer::ClearDefaultFramebuffer(W, H, {1, 1, 1});
    r.Draw(Items(r), camera);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, W, H, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    CheckGlError("window read");
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  testing::SharedContext();
  // same pixels (rows flipped: the window reads bottom-up)
  int off = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      for (int k = 0; k < 3; ++k)
        off += std::abs(int(rgb[(static_cast<size_t>(H - 1 - v) * W + u) * 3 + k]) -
                        int(reference.rgb[(static_cast<size_t>(v) * W + u) * 3 + k])) > 8;
  EXPECT_LE(off, W * H * 3 / 100);
}

}  // namespace
}  // namespace pushtamp::render
