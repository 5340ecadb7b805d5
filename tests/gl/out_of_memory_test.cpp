// GL_OUT_OF_MEMORY, injected (LUCENT_INJECT_OOM, platform/gl_alloc.hpp) on
// each kind of allocation: the documented fallback is taken with a warning,
// and the frame stays within the fallback's bounds of the reference (rendered
// by a renderer without injection), never black, never a crash.
#include <algorithm>

#include <gtest/gtest.h>

#include "platform/gl_alloc.hpp"
#include "support/method_compare.hpp"
#include "support/run_command.hpp"
#include "support/scoped_env.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

class OutOfMemory : public test::MethodTest {
 protected:
  struct Outcome {
    render::ImageError err;
    std::vector<std::string> warnings;
    std::size_t map_bytes = 0;
    std::uint64_t fallback = 0;
    int merges = 0;
    bool pbuffer = false;
  };
  // `method` on `scene` with LUCENT_INJECT_OOM=`inject`, against a clean reference.
  Outcome run(const Scene& scene, Method method, const char* inject,
              const RendererDesc& desc = test::sized(200, 120)) {
    auto clean = Renderer::create(display(), scene, test::sized(200, 120));
    EXPECT_TRUE(clean.ok());
    EXPECT_TRUE((*clean)->render(Method::reference, 0).ok());
    const Image ref = (*clean)->readback();
    std::vector<std::uint8_t> covered;
    (*clean)->countFragments(&covered);
    clean->reset();

    Outcome o;
    test::ScopedEnv env("LUCENT_INJECT_OOM", inject);
    resetAllocationInjection();
    auto r = Renderer::create(display(), scene, desc);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r.ok()) return o;
    const Status s = (*r)->render(method, 0);
    EXPECT_TRUE(s.ok()) << inject << ": " << s.error().message;
    o.err = compareImages((*r)->readback(), ref, covered);
    o.warnings = (*r)->warnings();
    o.map_bytes = (*r)->lightMapBytes();
    o.fallback = (*r)->fallbackPasses();
    o.merges = (*r)->mergesLastFrame();
    o.pbuffer = (*r)->target().usesPbuffer();
    std::printf("%-12s %-10s p99.9 %3d max %3d  maps %zu B  fallback %llu  merges %d  warnings %zu%s%s\n", inject,
                methodName(method), o.err.p999, o.err.max, o.map_bytes, (unsigned long long)o.fallback, o.merges,
                o.warnings.size(), o.warnings.empty() ? "" : ": ", o.warnings.empty() ? "" : o.warnings.back().c_str());
    return o;
  }
  static bool warned(const Outcome& o, const char* what) {
    for (const std::string& w : o.warnings)
      if (w.find(what) != std::string::npos) return true;
    return false;
  }
};

TEST_F(OutOfMemory, LightMapsShrinkThenGoPerPixel) {
  const Scene s = load("tests/scenes/lm_room_mixed.json");
  for (Method m : {Method::accumulate, Method::modulate, Method::multi}) {
    const Outcome full = run(s, m, "");
    // The first map fails: all of them again at half the size.
    const Outcome smaller = run(s, m, "light_map:1");
    EXPECT_TRUE(warned(smaller, "GL_OUT_OF_MEMORY at")) << methodName(m);
    EXPECT_LT(smaller.map_bytes, full.map_bytes) << methodName(m);
    EXPECT_GT(smaller.map_bytes, 0u);
    // Half-size maps (64 texels f16) meet the light-map goals of p99.9 <= 3
    // on their own; measured equal to the full size here. modulate's error
    // is its overlaps' (DRC), the same with either map.
    EXPECT_LE(smaller.err.p999, full.err.p999 + 3) << methodName(m);
    // Every map fails: no maps, every light per pixel.
    const Outcome none = run(s, m, "light_map");
    EXPECT_TRUE(warned(none, "drawn per pixel")) << methodName(m);
    EXPECT_EQ(none.map_bytes, 0u);
    if (m != Method::modulate) {
      EXPECT_LE(none.err.p999, 2) << methodName(m);
      EXPECT_LE(none.err.max, 3) << methodName(m);
    } else {
      // Per pixel, modulate's passes are its spot fallback's: exact where
      // one light reaches, so no worse than with maps (measured 1 vs 123).
      EXPECT_GT(none.fallback, 0u);
      EXPECT_LE(none.err.p999, full.err.p999);
    }
  }
}

TEST_F(OutOfMemory, CookiesAndTablesThatCannotBeMadeSendTheirLightsPerPixel) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;

  // The glTF room with two spots: every light-map allocation fails, cookies
  // and radial tables among them (they share the kind), so the spots and
  // the Duck's curved piece are drawn per pixel, with a warning.
  const Scene s = load("tests/scenes/gltf_room_spots.json");
  for (Method m : {Method::multi, Method::radial, Method::automatic}) {
    // (auto priced so that it takes the Duck's tables where it can: on
    // llvmpipe's own profile it draws that piece per pixel.) A warning
    // exactly where the plan, with memory, asks for a cookie or a table:
    // on the GLES2-minimum rerun auto's Duck goes per pixel in one pass
    // (8-bit tables send its bright light per pixel), and asks for none.
    const RendererDesc desc = test::sizedFreeTables(200, 120);
    bool asks = false;
    {
      auto clean = Renderer::create(display(), s, desc);
      ASSERT_TRUE(clean.ok());
      ASSERT_TRUE((*clean)->render(m, 0).ok());
      for (const PlannedPass& p : (*clean)->lastPlan()->passes)
        asks = asks || p.kind == PassKind::radial || p.kind == PassKind::volume || p.spots > 0;
    }
    if (m != Method::automatic) {
      EXPECT_TRUE(asks) << methodName(m);
    }
    const Outcome o = run(s, m, "light_map", desc);
    EXPECT_EQ(warned(o, "spot cookie or falloff table"), asks) << methodName(m);
    EXPECT_EQ(o.map_bytes, 0u) << methodName(m);
    // auto merges the room's quads: 4 / 5 on aarch64 (kCrossArchMergeLevels).
    EXPECT_LE(o.err.p999, 2 + test::kCrossArchMergeLevels) << methodName(m);
    EXPECT_LE(o.err.max, 3 + test::kCrossArchMergeLevels) << methodName(m);
  }
}

TEST_F(OutOfMemory, MergedTexturesFallBackToUnmergedPasses) {
  const Scene s = load("tests/scenes/goal_room_static.json");
  const Outcome full = run(s, Method::merged, "");
  ASSERT_GT(full.merges, 0);
  for (const char* inject : {"merged:1", "merged"}) {
    const Outcome o = run(s, Method::merged, inject);
    EXPECT_TRUE(warned(o, "drawn unmerged")) << inject;
    EXPECT_LT(o.merges, full.merges) << inject;
    // Unmerged surfaces are drawn by multi (the goal bound, p99.9 <= 3, max
    // <= 6); merged ones keep merged's own error (2 / 3 on x86, 4 / 5 on
    // aarch64's 128-bit filtering: see kCrossArchLevels in support/method_compare.hpp).
    EXPECT_LE(o.err.p999, std::max(3, full.err.p999)) << inject;
    EXPECT_LE(o.err.max, std::max(6, full.err.max)) << inject;
  }
  const Outcome a = run(s, Method::automatic, "merged");
  EXPECT_EQ(a.merges, 0);
  EXPECT_LE(a.err.p999, 3);
}

TEST_F(OutOfMemory, LightBufferFallsBackToEightBitSums) {
  if (!display().caps().half_float_target) GTEST_SKIP() << "no half-float light buffer to lose on this device";
  const Outcome o = run(load("tests/scenes/lm_room_one.json"), Method::accumulate, "light_buffer");
  EXPECT_TRUE(warned(o, "8-bit framebuffer"));
  // LightMapEdges.EightBitFallback's bound for this scene.
  EXPECT_LE(o.err.p999, 1);
  EXPECT_LE(o.err.max, 2);
}

TEST_F(OutOfMemory, WithoutItsLightBufferAutoDrawsTheBatchInTiles) {
  // docs/planner.md, "Batches": the floor auto batches, its light buffer
  // refused. The frame is planned again without batches: tiles, as on a
  // device without half floats, within their own bound.
  if (!display().caps().half_float_target) GTEST_SKIP() << "no half-float light buffer to lose on this device";
  const Scene s = test::manyLightFloor(2000, 0.004);
  const Outcome o = run(s, Method::automatic, "light_buffer");
  EXPECT_TRUE(warned(o, "no batches"));
  RendererDesc tiles = test::sized(200, 120);
  tiles.batches = false;
  const Outcome t = run(s, Method::automatic, "", tiles);
  EXPECT_EQ(o.err.max, t.err.max);
  EXPECT_EQ(o.err.p999, t.err.p999);
}

TEST_F(OutOfMemory, TexturesShrinkAndTheFrameTargetFallsBackToAPbuffer) {
  const Scene room = load("assets/scenes/gltf_room.json");
  const Outcome t = run(room, Method::reference, "texture:1");
  EXPECT_TRUE(warned(t, "uploaded at"));
  // A texture at half its size against the full one: the tiles' edges
  // blurred (measured p99.9 21, max 30), the lighting exact; a black or
  // untextured floor would be off by 100 and more.
  EXPECT_LE(t.err.p999, 30);
  EXPECT_GT(t.err.psnr, 25);
  const Outcome f = run(room, Method::automatic, "frame");
  EXPECT_TRUE(f.pbuffer);
  EXPECT_TRUE(warned(f, "pbuffer"));
  EXPECT_LE(f.err.p999, 3 + 1);  // the pbuffer's own rounding (see RenderTarget tests)
}

}  // namespace
