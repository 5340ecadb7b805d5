// The capability probe on a real Mesa GLES2 context.
#include <cstdlib>

#include <gtest/gtest.h>

#include "platform/gl.hpp"
#include "support/gl_fixture.hpp"
#include "support/scoped_env.hpp"

namespace {

using namespace lucent;
using lucent::test::GlTest;

class Caps : public GlTest {};

TEST_F(Caps, ReportsAGles2ContextAtLeastAtTheMinimums) {
  const lucent::Caps& c = display().caps();
  EXPECT_EQ(c.gl_version.rfind("OpenGL ES 2.0", 0), 0u) << c.gl_version;
  EXPECT_FALSE(c.gl_renderer.empty());
  EXPECT_FALSE(c.extensions.empty());
  const Limits& l = c.limits;
  const Limits& m = kGles2Minimums;
  EXPECT_GE(l.max_texture_size, m.max_texture_size);
  EXPECT_GE(l.max_texture_image_units, m.max_texture_image_units);
  EXPECT_GE(l.max_varying_vectors, m.max_varying_vectors);
  EXPECT_GE(l.max_vertex_uniform_vectors, m.max_vertex_uniform_vectors);
  EXPECT_GE(l.max_fragment_uniform_vectors, m.max_fragment_uniform_vectors);
  EXPECT_GT(l.max_viewport_dims[0], 0);
  // llvmpipe has fragment highp at fp32.
  EXPECT_TRUE(c.fragment_highp);
  EXPECT_GE(c.fragment_highp_bits, 23);
  EXPECT_GT(c.fragment_mediump_bits, 0);
  EXPECT_EQ(display().egl().platform, "surfaceless");
}

TEST_F(Caps, LoadsExtensionEntryPointsWhenPresent) {
  if (!display().caps().khr_debug) GTEST_SKIP() << "GL_KHR_debug missing on this driver";
  EXPECT_NE(display().ext().debugMessageCallback, nullptr);
  EXPECT_NE(display().ext().getDebugMessageLog, nullptr);
}

TEST_F(Caps, EnvironmentSwitchHidesExtensions) {
  const lucent::Caps c = [] {
    test::ScopedEnv off("LUCENT_DISABLE_EXTENSIONS", "GL_KHR_debug,GL_OES_depth24");
    return probeCaps();
  }();
  EXPECT_FALSE(c.hasExtension("GL_KHR_debug"));
  EXPECT_FALSE(c.khr_debug);
  EXPECT_FALSE(c.oes_depth24);
  if (display().caps().khr_debug) {
    ASSERT_EQ(c.disabled.size(), display().caps().oes_depth24 ? 2u : 1u);
  }
  EXPECT_EQ(loadGlExt(c).debugMessageCallback, nullptr);
}

TEST_F(Caps, MinimumsSwitchClampsTheLimits) {
  const lucent::Caps c = [] {
    test::ScopedEnv on("LUCENT_GLES2_MINIMUMS", "1");
    return probeCaps();
  }();
  EXPECT_TRUE(c.minimums);
  const Limits& l = c.limits;
  const Limits& m = kMinimumDevice;
  EXPECT_EQ(l.max_texture_size, m.max_texture_size);  // llvmpipe offers 16384
  EXPECT_EQ(l.max_renderbuffer_size, m.max_renderbuffer_size);
  EXPECT_EQ(l.max_texture_image_units, 8);
  EXPECT_EQ(l.max_combined_texture_image_units, 8);
  EXPECT_EQ(l.max_varying_vectors, 8);
  EXPECT_EQ(l.max_vertex_uniform_vectors, 128);
  EXPECT_EQ(l.max_fragment_uniform_vectors, 16);
  EXPECT_EQ(l.max_viewport_dims[0], 2048);
  const lucent::Caps off = [] {
    test::ScopedEnv zero("LUCENT_GLES2_MINIMUMS", "0");
    return probeCaps();
  }();
  EXPECT_FALSE(off.minimums);
}

TEST_F(Caps, ErrorTrapSeesGlErrors) {
  GlErrorTrap* t = trap_.get();
  glBindTexture(0x1234, 0);  // GL_INVALID_ENUM on purpose
  const auto errors = t->drain();
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(t->drain().empty());
}

TEST(Platform, MissingSurfacelessPlatformIsAPlatformError) {
  auto d = [] {
    test::ScopedEnv off("LUCENT_DISABLE_EXTENSIONS", "EGL_MESA_platform_surfaceless");
    return Display::create();
  }();
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().kind, ErrorKind::platform);
  EXPECT_NE(d.error().message.find("EGL_MESA_platform_surfaceless"), std::string::npos);
}

TEST(Platform, PbufferContextWorks) {
  DisplayDesc desc;
  desc.force_pbuffer = true;
  desc.width = 16;
  desc.height = 8;
  auto d = Display::create(desc);
  ASSERT_TRUE(d.ok()) << d.error().message;
  test::pinLoadedLibraries();  // see driverHas in cli_render_test.cpp
  EXPECT_TRUE((*d)->hasPbuffer());
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  std::uint8_t px[4] = {};
  glReadPixels(15, 7, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
  EXPECT_EQ(px[0], 255);
  EXPECT_EQ(px[1], 0);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
