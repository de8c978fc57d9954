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
