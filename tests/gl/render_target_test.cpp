// The frame target: FBO and pbuffer give the same image, rows come back top
// first, and fragment counting is exact.
#include <optional>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/scoped_env.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class RenderTargetTest : public GlTest {};

TEST_F(RenderTargetTest, ReadbackIsTopRowFirst) {
  // Only the upper half of the view holds the quad.
  Scene s = test::fullScreenQuad({1, 0, 0});
  s.surfaces[0].quad = {{-4, 0.05, 0}, {8, 0, 0}, {0, 4, 0}};
  auto r = Renderer::create(display(), s, test::sized(64, 32));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE((*r)->render(Method::unlit, 0).ok());
  const Image img = (*r)->readback();
  EXPECT_EQ(img.at(10, 2)[0], 255);
  EXPECT_EQ(img.at(10, 29)[0], 0);
  EXPECT_EQ(img.at(10, 29)[3], 255);
}

TEST_F(RenderTargetTest, CountsEveryFragmentOnce) {
  const Scene s = test::fullScreenQuad({0.5, 0.5, 0.5});
  auto r = Renderer::create(display(), s, test::sized(96, 40));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE((*r)->render(Method::unlit, 0).ok());
  EXPECT_EQ((*r)->frameCounters().passes, 1u);
  EXPECT_EQ((*r)->countFragments(), 96u * 40u);
  // The reference over the same quad: one pass, the same fragments.
  ASSERT_TRUE((*r)->render(Method::reference, 0).ok());
  EXPECT_EQ((*r)->countFragments(), 96u * 40u);
}

TEST_F(RenderTargetTest, FboAndPbufferAgree) {
  auto scene = assets::loadScene(test::sourcePath("tests/scenes/floor.json"));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  auto fbo = Renderer::create(display(), *scene, test::sized(160, 96));
  ASSERT_TRUE(fbo.ok()) << fbo.error().message;
  EXPECT_FALSE((*fbo)->target().usesPbuffer());
  ASSERT_TRUE((*fbo)->render(Method::reference, 0).ok());
  const Image a = (*fbo)->readback();

  Image b;
  {
    auto force = std::make_optional<test::ScopedEnv>("LUCENT_FORCE_PBUFFER", "1");
    auto other = Display::create();
    ASSERT_TRUE(other.ok()) << other.error().message;
    auto pb = Renderer::create(**other, *scene, test::sized(160, 96));
    force.reset();
    ASSERT_TRUE(pb.ok()) << pb.error().message;
    EXPECT_TRUE((*pb)->target().usesPbuffer());
    ASSERT_TRUE((*pb)->render(Method::reference, 0).ok());
    b = (*pb)->readback();
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  }
  ASSERT_TRUE(display().makeCurrent().ok());
  // llvmpipe rasterizes its window-system buffers flipped, so a few pixel
  // centres interpolate differently: each must hold to the evaluator.
  for (const Image* img : {static_cast<const Image*>(&a), static_cast<const Image*>(&b)}) {
    const test::PixelDiff d = test::compareWithEvaluator(*scene, *img, 0);
    EXPECT_GT(d.compared, 5000u);
    EXPECT_LE(d.max, 1) << (img == &a ? "fbo " : "pbuffer ") << d.worst;
  }
}

TEST_F(RenderTargetTest, SizeBeyondTheDeviceIsAPlatformError) {
  const Scene s = test::fullScreenQuad({1, 1, 1});
  const int tooBig = display().caps().limits.max_renderbuffer_size + 1;
  auto r = Renderer::create(display(), s, test::sized(tooBig, 4));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::platform);
  EXPECT_NE(r.error().message.find("outside this device's limits"), std::string::npos);
}

}  // namespace
