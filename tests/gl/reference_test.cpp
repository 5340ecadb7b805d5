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
  test::PixelDiff run(const Scene& scene, int w, int h, int frame, int stride = 1) {
    auto r = Renderer::create(display(), scene, test::sized(w, h));
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r.ok()) return {};
    EXPECT_TRUE((*r)->referenceHighp());
    EXPECT_TRUE((*r)->render(Method::reference, frame).ok());
    passes_ = (*r)->frameCounters().passes;
    lightsPerPass_ = (*r)->lightsPerReferencePass();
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
  // More lights than one pass holds: later passes add on the framebuffer,
  // each adding one rounding, so two passes may differ by two levels.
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
  // Under LUCENT_GLES2_MINIMUMS a pass holds 3 lights, not 32: 16 passes.
  const int per_pass = (48 + lightsPerPass_ - 1) / lightsPerPass_;
  EXPECT_LE(d.max, 2 + test::referenceRoundingMax(per_pass)) << d.worst;
  EXPECT_LE(d.p999, 1 + test::referenceRoundingP999(per_pass));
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
