// Light-map methods against the reference at 800x480 (issue: canonical 2D
// light maps). Bounds are the accuracy goals; goldens are always the
// reference method's own output.
#include <cstdio>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "support/gl_fixture.hpp"
#include "support/method_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class LightMaps : public GlTest {
 protected:
  Scene load(const char* file) {
    auto s = assets::loadScene(test::sourcePath(file));
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s.ok() ? s.value() : Scene{};
  }
  test::MethodRun run(const Scene& s, Method m, RendererDesc d = test::sized(800, 480)) {
    test::MethodRun r = test::runAgainstReference(display(), s, m, d);
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  }
};

TEST_F(LightMaps, AccumulateInverseSquare) {
  for (const char* file : {"tests/scenes/lm_floor.json", "tests/scenes/lm_room_32.json"}) {
    const test::MethodRun r = run(load(file), Method::accumulate);
    test::printRun(file, r);
    EXPECT_LE(r.err.p999, 2) << file;
    EXPECT_LE(r.err.max, 4) << file;
    EXPECT_EQ(r.light_maps, 1) << "all inverse-square: exactly one map";
    EXPECT_EQ(r.fallback_passes, 0u);
  }
}

TEST_F(LightMaps, ThirtyTwoInverseSquareLightsFitIn64KiB) {
  const test::MethodRun r = run(load("tests/scenes/lm_room_32.json"), Method::accumulate);
  EXPECT_LE(r.light_map_bytes, 64u * 1024u);
  EXPECT_GT(r.passes, 32u);  // light passes on top of ambient and albedo
}

TEST_F(LightMaps, AccumulateMixedAttenuation) {
  const test::MethodRun r = run(load("tests/scenes/lm_room_mixed.json"), Method::accumulate);
  test::printRun("lm_room_mixed accumulate", r);
  EXPECT_LE(r.err.p999, 3);
  EXPECT_LE(r.err.max, 6);
}

TEST_F(LightMaps, ModulateOneLightPlusAmbient) {
  const test::MethodRun r = run(load("tests/scenes/lm_room_one.json"), Method::modulate);
  test::printRun("lm_room_one modulate", r);
  EXPECT_LE(r.err.p999, 3);
  EXPECT_LE(r.err.max, 4);
}

TEST_F(LightMaps, ModulateDepartsWithOverlappingLights) {
  // Products are not sums: measured and reported, no bound, but it must
  // actually depart (or the test scene overlaps nothing).
  const test::MethodRun many = run(load("tests/scenes/lm_room_32.json"), Method::modulate);
  const test::MethodRun mixed = run(load("tests/scenes/lm_room_mixed.json"), Method::modulate);
  test::printRun("lm_room_32 modulate (no bound)", many);
  test::printRun("lm_room_mixed modulate (no bound)", mixed);
  EXPECT_GT(many.err.max, 4);
}

TEST_F(LightMaps, VertexIsMeasured) {
  RendererDesc d = test::sized(800, 480);
  for (int n : {1, 8, 32}) {
    d.tessellate = n;
    const test::MethodRun r = run(load("tests/scenes/lm_room_mixed.json"), Method::vertex, d);
    char what[64];
    std::snprintf(what, sizeof what, "lm_room_mixed vertex, tessellate %d", n);
    test::printRun(what, r);
  }
}

}  // namespace

namespace {

// The measurement behind the defaults: error against map size and format,
// for one inverse-square light and one mixed light, accumulate with and
// without 2x overbright. Larger maps must not be worse than the smallest.
TEST_F(LightMaps, ErrorAgainstMapSizeAndFormat) {
  Scene base = load("tests/scenes/lm_floor.json");
  base.lights.resize(1);
  base.lights[0].position = {-0.5, 1.2, 0.5};
  base.lights[0].color = {1.2, 1.1, 1.0};
  Scene mixed = base;
  mixed.lights[0].attenuation = {0.4, 0.6, 0.5};
  for (const auto& [name, scene] : {std::pair<const char*, const Scene*>{"inverse-square", &base},
                                    {"mixed [0.4,0.6,0.5]", &mixed}}) {
    int first = -1, last = -1;
    for (MapFormat f : {MapFormat::l8, MapFormat::f16})
      for (int buffer = 0; buffer < 4; ++buffer)  // half-float light buffer, then 8-bit headrooms
        for (int size : {16, 32, 64, 128, 256}) {
          RendererDesc d = test::sized(800, 480);
          d.maps.size = size;
          d.maps.format = f;
          d.light_buffer = buffer == 0;
          d.headroom = buffer == 3   ? RendererDesc::Headroom::none
                       : buffer == 2 ? RendererDesc::Headroom::overbright_2x
                                     : RendererDesc::Headroom::adaptive;
          const test::MethodRun r = run(*scene, Method::accumulate, d);
          char what[96];
          const char* how[] = {"f16 buffer", "8-bit adaptive", "8-bit 2x", "8-bit 1x"};
          std::snprintf(what, sizeof what, "%s %s map %s %d", name, how[buffer], mapFormatName(f), size);
          test::printRun(what, r);
          const bool def = f == MapFormat::l8 && buffer == 0;
          if (def && size == 16) first = r.err.max;
          if (def && size == 256) last = r.err.max;
        }
    EXPECT_LE(last, first) << name;
  }
}

}  // namespace
