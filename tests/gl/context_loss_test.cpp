// Context loss: the EGL context is destroyed mid-run and a new one made
// (Display::recreateContext); the renderer says so, rebuilds every resource
// from the CPU-side scene, and draws the same frame as before. Resets that
// GL_KHR_robustness would report are injected (llvmpipe never resets).
#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "gl/gl_object.hpp"
#include "lighting/image_metrics.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

constexpr Method kAll[] = {Method::reference, Method::reference_mediump, Method::vertex, Method::modulate,
                           Method::accumulate, Method::merged, Method::multi, Method::automatic, Method::unlit};

Scene loadScene(const char* file) {
  auto s = assets::loadScene(test::sourcePath(file));
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s.ok() ? s.value() : Scene{};
}

TEST(ContextLoss, NextFrameAfterARecreatedContextEqualsTheFrameBefore) {
  auto display = Display::create();
  ASSERT_TRUE(display.ok()) << display.error().message;
  test::pinLoadedLibraries();
  for (const char* file : {"assets/scenes/gltf_room.json", "assets/scenes/demo.json"}) {
    const Scene scene = loadScene(file);
    for (Method m : kAll) {
      auto r = Renderer::create(**display, scene, test::sized(200, 120));
      ASSERT_TRUE(r.ok()) << r.error().message;
      ASSERT_TRUE((*r)->render(m, 2).ok());
      const Image before = (*r)->readback();
      const std::size_t maps = (*r)->lightMapBytes(), merged = (*r)->mergedBytes(), textures = (*r)->textureBytes(),
                        buffers = (*r)->bufferBytes();

      ASSERT_TRUE((*display)->recreateContext().ok());
      const Status lost = (*r)->render(m, 2);
      ASSERT_FALSE(lost.ok()) << methodName(m) << ": the old context's objects are gone";
      EXPECT_EQ(lost.error().kind, ErrorKind::platform);
      EXPECT_NE(lost.error().message.find("rebuild"), std::string::npos) << lost.error().message;
      EXPECT_TRUE((*r)->contextLost());

      ASSERT_TRUE((*r)->rebuild().ok());
      EXPECT_FALSE((*r)->contextLost());
      ASSERT_TRUE((*r)->render(m, 2).ok());
      const ImageError e = compareImages((*r)->readback(), before, {});
      EXPECT_EQ(e.max, 0) << file << " " << methodName(m) << " at " << e.worst_x << "," << e.worst_y;
      EXPECT_EQ((*r)->lightMapBytes(), maps) << methodName(m);
      EXPECT_EQ((*r)->mergedBytes(), merged) << methodName(m);
      EXPECT_EQ((*r)->textureBytes(), textures) << methodName(m);
      EXPECT_EQ((*r)->bufferBytes(), buffers) << methodName(m);
      EXPECT_EQ((*r)->rebuilds(), 1);
    }
  }
}

TEST(ContextLoss, HundredCyclesLeaveTheObjectCountAtItsBaseline) {
  auto display = Display::create();
  ASSERT_TRUE(display.ok()) << display.error().message;
  test::pinLoadedLibraries();
  const Scene scene = loadScene("assets/scenes/gltf_room.json");
  const std::int64_t empty = gLiveGlNames.load();
  auto r = Renderer::create(**display, scene, test::sized(64, 48));
  ASSERT_TRUE(r.ok()) << r.error().message;
  // One frame of each kind of pass: maps, the light buffer, merges.
  for (Method m : {Method::accumulate, Method::automatic, Method::merged}) ASSERT_TRUE((*r)->render(m, 0).ok());
  const Image first = (*r)->readback();
  const std::int64_t baseline = gLiveGlNames.load();
  ASSERT_GT(baseline, empty);
  // Each cycle rebuilds and draws auto; every tenth draws all three again,
  // so each kind of resource is made anew and counted. Under the
  // sanitizers a rebuild's shader compiles take about 2 s: 100 cycles took
  // 221 s there alone, against the 300 s test timeout, and CI runs another
  // test beside it. 50 cycles there, 100 elsewhere.
#ifdef LUCENT_SANITIZE
  constexpr int kCycles = 50;
#else
  constexpr int kCycles = 100;
#endif
  for (int cycle = 1; cycle <= kCycles; ++cycle) {
    ASSERT_TRUE((*display)->recreateContext().ok()) << cycle;
    ASSERT_FALSE((*r)->render(Method::automatic, 0).ok());
    ASSERT_TRUE((*r)->rebuild().ok()) << cycle;
    ASSERT_TRUE((*r)->render(Method::automatic, cycle).ok()) << cycle;
    if (cycle % 10 == 0) {
      for (Method m : {Method::accumulate, Method::merged}) ASSERT_TRUE((*r)->render(m, cycle).ok()) << cycle;
      ASSERT_EQ(gLiveGlNames.load(), baseline) << "cycle " << cycle;
    }
    ASSERT_EQ(glGetError(), GLenum(GL_NO_ERROR)) << cycle;
  }
  ASSERT_TRUE((*r)->render(Method::merged, 0).ok());
  EXPECT_EQ(compareImages((*r)->readback(), first, {}).max, 0);
  r->reset();
  EXPECT_EQ(gLiveGlNames.load(), empty) << "every name is given back";
}

TEST(ContextLoss, RebuildOnALiveContextGivesItsNamesBack) {
  auto display = Display::create();
  ASSERT_TRUE(display.ok()) << display.error().message;
  test::pinLoadedLibraries();
  const Scene scene = loadScene("assets/scenes/demo.json");
  auto r = Renderer::create(**display, scene, test::sized(96, 64));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  const Image before = (*r)->readback();
  const std::int64_t names = gLiveGlNames.load();
  ASSERT_TRUE((*r)->rebuild().ok());  // the old core's names are deleted, in their own context
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  EXPECT_EQ(gLiveGlNames.load(), names);
  EXPECT_EQ(compareImages((*r)->readback(), before, {}).max, 0);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST(ContextLoss, AReportedResetStopsRenderingUntilRebuilt) {
  auto display = Display::create();
  ASSERT_TRUE(display.ok()) << display.error().message;
  test::pinLoadedLibraries();
  // llvmpipe has GL_KHR_robustness (and the context asked for lose-on-reset);
  // softpipe has neither robustness extension, and so no detection.
  const Caps& caps = (*display)->caps();
  EXPECT_EQ((*display)->resetDetection(),
            caps.hasExtension("GL_KHR_robustness") || caps.hasExtension("GL_EXT_robustness"));
  EXPECT_EQ((*display)->resetStatus(), ContextReset::none);
  const Scene scene = loadScene("assets/scenes/demo.json");
  auto r = Renderer::create(**display, scene, test::sized(96, 64));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  const Image before = (*r)->readback();

  (*display)->injectResetForTesting(ContextReset::guilty);
  const Status s = (*r)->render(Method::automatic, 0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("reset (guilty)"), std::string::npos) << s.error().message;
  EXPECT_TRUE((*r)->contextLost());
  EXPECT_EQ((*r)->lastReset(), ContextReset::guilty);
  EXPECT_FALSE((*r)->render(Method::automatic, 0).ok()) << "still lost until rebuilt";

  ASSERT_TRUE((*display)->recreateContext().ok());
  ASSERT_TRUE((*r)->rebuild().ok());
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  EXPECT_EQ(compareImages((*r)->readback(), before, {}).max, 0);
}

}  // namespace
