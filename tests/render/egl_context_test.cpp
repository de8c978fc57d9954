#include "engine/render/egl_context.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "engine/render/gl.h"
#include "engine/render/renderer.h"
#include "tests/render/gl_fixture.h"

namespace pushtamp::render {
namespace {

TEST(EglContext, HeadlessContextIsOpenGl33CoreOrNewer) {
  EglContext& context = testing::SharedContext();
  EXPECT_TRUE(HaveCurrentGlContext());
  EXPECT_FALSE(context.renderer().empty());
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  EXPECT_GE(major * 10 + minor, 33) << context.description();
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT) << context.description();
}

TEST(EglContext, PlatformWordsParseAndUnknownWordsAreErrors) {
  EXPECT_EQ(ParseEglPlatform("auto"), EglPlatform::kAuto);
  EXPECT_EQ(ParseEglPlatform("device"), EglPlatform::kDevice);
  EXPECT_EQ(ParseEglPlatform("surfaceless"), EglPlatform::kSurfaceless);
  EXPECT_THROW(ParseEglPlatform("x11"), Error);
}

// the death tests re-run this binary for just the one test, so glvnd starts fresh and sees
// the environment set inside the statement
class EglContextDeathTest : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

TEST_F(EglContextDeathTest, NoEglVendorGivesACleanErrorNotACrash) {
  EXPECT_EXIT(
      {
        setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json", 1);
        try {
          EglContext::Create();
        } catch (const NoGlContextError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(3);
        }
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "no opengl 3.3 context available");
}

TEST_F(EglContextDeathTest, RendererWithoutACurrentContextThrows) {
  EXPECT_EXIT(
      {
        try {
          Renderer renderer;
        } catch (const NoGlContextError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(3);
        }
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "no opengl context is current");
}

}  // namespace
}  // namespace pushtamp::render

namespace pushtamp::render {
namespace {

// the egl device path (a gpu in production; mesa also offers a software device here) draws
// the same pixels as the surfaceless path
TEST(EglContext, DevicePlatformDrawsLikeSurfaceless) {
  Frame frames[2];
  for (int k = 0; k < 2; ++k) {
    std::unique_ptr<EglContext> own;
    if (k == 1) {
      EglOptions options;
      options.platform = EglPlatform::kDevice;
      try {
        own = EglContext::Create(options);
      } catch (const NoGlContextError& e) {
        testing::SharedContext();
        GTEST_SKIP() << "no egl device here: " << e.what();
      }
      EXPECT_EQ(own->platform(), "device");
    } else {
      testing::SharedContext();
    }
    Renderer renderer;
    DrawItem cube;
    cube.mesh = renderer.unit_box();
    cube.X_WM = Eigen::Translation3d(0.5, 0.0, 0.025) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    cube.scale_M = Eigen::Vector3f::Constant(0.05f);
    cube.body_id = 4;
    const Camera camera = Camera::Perspective(48, 32, 1.1, 0.1, 1.0, LookAt({0.5, 0, 0.5}, {0.5, 0, 0}, {1, 0, 0}));
    std::unique_ptr<OffscreenTarget> target;
    frames[k] = RenderFrame(renderer, &target, {cube}, camera, {1, 1, 1});
  }
  testing::SharedContext();
  EXPECT_EQ(frames[0].body_id, frames[1].body_id);
  ASSERT_EQ(frames[0].depth_m.size(), frames[1].depth_m.size());
  for (size_t i = 0; i < frames[0].depth_m.size(); ++i) EXPECT_NEAR(frames[0].depth_m[i], frames[1].depth_m[i], 1e-6);
}

}  // namespace
}  // namespace pushtamp::render
