// The GPU reference against the CPU evaluator (docs/architecture.md, "The lighting contract"): at most one
// 8-bit level apart at every interior pixel compared.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/method_compare.hpp"
#include "support/scenes.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class Reference : public GlTest {
 protected:
  test::PixelDiff run(const Scene& scene, int w, int h, int frame, int stride = 1, bool light_buffer = true) {
    RendererDesc desc = test::sized(w, h);
    desc.light_buffer = light_buffer;
    auto r = Renderer::create(display(), scene, desc);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r.ok()) return {};
    EXPECT_TRUE((*r)->referenceHighp());
    EXPECT_TRUE((*r)->render(Method::reference, frame).ok());
    passes_ = (*r)->frameCounters().passes;
    lightsPerPass_ = (*r)->lightsPerReferencePass();
    lightBuffer_ = (*r)->usesLightBuffer();
    return test::compareWithEvaluator(scene, (*r)->readback(), frame, stride);
  }
  static void report(const char* what, const test::PixelDiff& d) {
    std::printf("%s: %zu pixels, max %d, p99.9 %d, rmse %.3f, >1: %zu\n", what, d.compared, d.max,
                d.p999, d.rmse, d.over(1));
  }
  Scene load(const char* file) {
    auto s = assets::loadScene(test::sourcePath(file));
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s.ok() ? s.value() : Scene{};
  }
  std::uint64_t passes_ = 0;
  int lightsPerPass_ = 1;
  bool lightBuffer_ = false;
};

TEST_F(Reference, FloorWithPointAndSpotLights) {
  const test::PixelDiff d = run(load("tests/scenes/floor.json"), 400, 300, 0);
  report("reference floor", d);
  EXPECT_GE(d.compared, 1000u);
  EXPECT_LE(d.max, 1) << d.worst;
  EXPECT_EQ(d.background_wrong, 0u);
}

TEST_F(Reference, TexturedWallsAndALightBehindOne) {
  const test::PixelDiff d = run(load("tests/scenes/walls.json"), 400, 300, 0);
  report("reference walls", d);
  EXPECT_GE(d.compared, 1000u);
  EXPECT_LE(d.max, 1) << d.worst;
}

TEST_F(Reference, OrbitingLightAtALaterFrame) {
  const Scene demo = load("assets/scenes/demo.json");
  const test::PixelDiff d = run(demo, 400, 240, 37);
  report("reference demo frame 37", d);
  EXPECT_GE(d.compared, 1000u);
  EXPECT_LE(d.max, 1) << d.worst;
}

TEST_F(Reference, ManyLightsSpanSeveralPasses) {
  // More lights than one pass holds: summed in the half-float light buffer
  // where the device has one (one rounding), else each later pass adds on
  // the framebuffer with one rounding, so two passes may differ by two levels.
  Scene s = load("tests/scenes/floor.json");
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> pos(-3.5, 3.5), height(0.3, 2.5), col(0.02, 0.12);
  s.lights.clear();
  for (int i = 0; i < 48; ++i) {
    Light l;
    l.position = {pos(rng), height(rng), pos(rng)};
    l.color = {col(rng), col(rng), col(rng)};
    l.attenuation = {0.2, 0.1, 0.4};
    s.lights.push_back(l);
  }
  const test::PixelDiff d = run(s, 320, 240, 0);
  report("reference 48 lights", d);
  EXPECT_GE(passes_, 2u);
  EXPECT_GE(d.compared, 1000u);
  EXPECT_EQ(lightBuffer_, display().caps().half_float_target);
  // Under LUCENT_GLES2_MINIMUMS a pass holds 3 lights, not 32: 16 passes,
  // in 8 bits (no half-float target there).
  const int roundings = lightBuffer_ ? 1 : (48 + lightsPerPass_ - 1) / lightsPerPass_;
  EXPECT_LE(d.max, lightBuffer_ ? 1 : 2 + test::referenceRoundingMax(roundings)) << d.worst;
  EXPECT_LE(d.p999, 1 + test::referenceRoundingP999(roundings));
}

TEST_F(Reference, DimLightsOverManyPassesAreSummedInTheLightBuffer) {
  // 1000 lights far over the floor, none falling off, each a 100th of a
  // level: 32 passes of 32 lights add 0.32 of a level each, which 8-bit
  // passes round away whole (the 20 000-light growth scene drew its floor
  // 5 levels under the CPU evaluator so). Summed in half floats, in groups
  // of about the root of the passes, the sum is within a level.
  Scene s = load("tests/scenes/floor.json");
  s.lights.clear();
  s.ambient = glm::dvec3(0.02);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> pos(-40, 40);
  for (int i = 0; i < 1000; ++i) {
    Light l;
    l.position = {pos(rng), 30.0, pos(rng)};
    l.color = glm::dvec3(1.0 / 255 / 100 / 0.8);
    l.attenuation = {1, 0, 0};
    s.lights.push_back(l);
  }
  const test::PixelDiff d = run(s, 80, 60, 0);
  report("reference 1000 dim lights", d);
  ASSERT_GE(d.compared, 1000u);
  if (!display().caps().half_float_target)
    GTEST_SKIP() << "no half-float target: the reference sums its passes in 8 bits (docs/accuracy.md)";
  EXPECT_TRUE(lightBuffer_);
  EXPECT_GE(passes_, 32u);  // every pass counted, the groups' sums and the copy too
  EXPECT_LE(d.max, 1) << d.worst;
  // The same in 8-bit passes, the light buffer switched off: llvmpipe loses
  // the lights' 7 levels or so; softpipe measured 0 (its blending lost
  // nothing here), so only the switch is asserted.
  const test::PixelDiff eight = run(s, 80, 60, 0, 1, false);
  report("reference 1000 dim lights, 8-bit passes", eight);
  EXPECT_FALSE(lightBuffer_);
}

TEST_F(Reference, NoLightsIsAmbientTimesAlbedo) {
  Scene s = load("tests/scenes/walls.json");
  s.lights.clear();
  const test::PixelDiff d = run(s, 200, 150, 0);
  EXPECT_GE(d.compared, 1000u);
  EXPECT_LE(d.max, 1) << d.worst;
}

TEST_F(Reference, EmptySceneIsBlack) {
  Scene s;
  s.materials.emplace_back();
  auto r = Renderer::create(display(), s, test::sized(32, 16));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::reference, 0).ok());
  EXPECT_EQ((*r)->frameCounters().draw_calls, 0u);
  const Image img = (*r)->readback();
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    ASSERT_EQ(img.rgba[i], 0);
    ASSERT_EQ(img.rgba[i + 3], 255);
  }
}

}  // namespace
