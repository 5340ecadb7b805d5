// The demo scene, rendered as `lucent render` does, checked pixel by pixel
// against the CPU evaluator (never against a PNG the renderer made).
#include <cstdio>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/scenes.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class Demo : public GlTest {};

TEST_F(Demo, MatchesTheCpuEvaluatorAt800x480) {
  auto scene = assets::loadScene(test::sourcePath("assets/scenes/demo.json"));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  auto r = Renderer::create(display(), *scene, test::sized(800, 480));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE((*r)->render(Method::reference, 0).ok());
  const test::PixelDiff d = test::compareWithEvaluator(*scene, (*r)->readback(), 0);
  std::printf("demo 800x480 vs CPU: %zu pixels, max %d, p99.9 %d, rmse %.3f, >0: %zu\n",
              d.compared, d.max, d.p999, d.rmse, d.over(0));
  EXPECT_GT(d.compared, 250000u);  // interior pixels of 384000
  EXPECT_LE(d.max, 1) << d.worst;
  EXPECT_EQ(d.background_wrong, 0u);
  EXPECT_EQ((*r)->frameCounters().passes, 4u);  // four quads, one pass
}

}  // namespace
