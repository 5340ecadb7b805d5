// Light-map methods against the reference at 800x480. Bounds are the
// methods' stated ones (docs/accuracy.md, "Bounds"); goldens are always the
// reference method's own output.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "lighting/evaluator.hpp"
#include "lighting/light_math.hpp"
#include "lighting/scene_frame.hpp"
#include "lighting/texgen.hpp"
#include "support/gl_fixture.hpp"
#include "support/scoped_env.hpp"
#include "support/method_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class LightMaps : public test::MethodTest {};

TEST_F(LightMaps, AccumulateInverseSquare) {
  for (const char* file : {"tests/scenes/lm_floor.json", "tests/scenes/lm_room_32.json"}) {
    const test::MethodRun r = run(load(file), Method::accumulate);
    test::printRun(file, r);
    // All inverse-square: one mix, with a map per extent class its uses
    // need (docs/accuracy.md, "Map extents").
    EXPECT_EQ(r.lattice_points, 1) << "all inverse-square: one mix";
    EXPECT_LE(r.light_maps, 3);
    // These bounds are the half-float light buffer's; the 8-bit sums' are
    // LightMapEdges.EightBitFallback's.
    if (!display().caps().half_float_target) continue;
    EXPECT_LE(r.err.p999, 2 + test::referenceRoundingP999(r)) << file;
    EXPECT_LE(r.err.max, 4 + test::referenceRoundingMax(r)) << file;
    EXPECT_EQ(r.fallback_passes, 0u);
  }
}

TEST_F(LightMaps, ABrightLowLightTakesTheFinerTierNotAPerPixelPass) {
  // docs/map_sizes.md, "The finer tier": the corpus' seed 5017, a light of
  // c 4.6 0.42 over a 10 x 10 floor. A 128-texel map does not filter its
  // peak (mapFiltersAt), a 256-texel one does: multi draws it from that
  // map, beside the budget, where it drew a per-pixel pass; without room
  // in the finer tier's budget, per pixel as before.
  Scene s;
  s.camera.position = {8.6, 8.9, 6.7};
  s.camera.target = {-0.56, 0.99, -1.68};
  s.ambient = glm::dvec3(0.04);
  Material m;
  m.base_color = {0.33, 0.57, 0.48};
  s.materials.push_back(m);
  Surface floor;
  floor.quad = {{-5.2, 0, 5.2}, {10.4, 0, 0}, {0, 0, -10.4}};
  s.surfaces.push_back(floor);
  Light l;
  l.position = {0.37, 0.42, 2.28};
  l.color = glm::dvec3(4.63);
  l.attenuation = {0, 0, 1.067};
  s.lights.push_back(l);
  const LightOnSurface p = placeLight(s.surfaces[0], surfaceFrame(floor.quad), l, l.position);
  const glm::dvec3 b = p.brightness * m.base_color;
  ASSERT_FALSE(mapFiltersAt(p.mix, p.needed_u, b, 128, 16, p.dim));
  ASSERT_TRUE(mapFiltersAt(p.mix, p.needed_u, b, 256, 16, p.dim));
  const RendererDesc d = test::sized(400, 240);
  auto r = Renderer::create(display(), s, d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE((*r)->render(Method::multi, 0).ok());
  const LightMapCache* maps = (*r)->lightMaps();
  ASSERT_NE(maps, nullptr);
  if (maps->fineSize() == 0) GTEST_SKIP() << "GL_MAX_TEXTURE_SIZE below 256: no finer tier";
  // 8-bit maps (no half floats) are 256 a side already, and this light is
  // too bright for them (tooBrightForL8Map): per pixel either way.
  if (maps->format() != MapFormat::f16) GTEST_SKIP() << "8-bit light maps: the light is drawn per pixel";
  ASSERT_EQ(maps->size(), 128);
  ASSERT_EQ(maps->entries().size(), 1u);
  EXPECT_EQ(maps->entries()[0].size, 256);
  const Plan& plan = *(*r)->lastPlan();
  ASSERT_EQ(plan.totals.passes, 1);
  EXPECT_EQ(plan.passes[0].kind, PassKind::map);
  const test::MethodRun fine = run(s, Method::multi, d);
  test::printRun("a bright low light, finer tier", fine);
  EXPECT_LE(fine.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(fine));
  // No room for it: a per-pixel pass, as before the finer tier.
  RendererDesc no_room = d;
  no_room.maps.fine_budget = 1;
  auto r2 = Renderer::create(display(), s, no_room);
  ASSERT_TRUE(r2.ok()) << r2.error().message;
  ASSERT_TRUE((*r2)->render(Method::multi, 0).ok());
  EXPECT_EQ((*r2)->lastPlan()->passes[0].kind, PassKind::pixel);
  EXPECT_EQ((*r2)->lightMapBytes(), 0u);
}

TEST_F(LightMaps, AccumulateUsesTheHalfFloatLightBufferWhereItCan) {
  const Scene scene = load("tests/scenes/lm_floor.json");  // outlives the renderer
  auto r = Renderer::create(display(), scene, test::sized(64, 48));
  ASSERT_TRUE(r.ok());
  const std::size_t before = (*r)->targetBytes();
  ASSERT_TRUE((*r)->render(Method::reference, 0).ok());
  EXPECT_EQ((*r)->targetBytes(), before) << "only accumulate needs the light buffer";
  ASSERT_TRUE((*r)->render(Method::accumulate, 0).ok());
  EXPECT_EQ((*r)->usesLightBuffer(), display().caps().half_float_target);
  if ((*r)->usesLightBuffer()) {
    EXPECT_EQ((*r)->targetBytes(), before + 64u * 48u * 8u);
  }
}

TEST_F(LightMaps, ThirtyTwoInverseSquareLightsFitIn64KiB) {
  const test::MethodRun r = run(load("tests/scenes/lm_room_32.json"), Method::accumulate);
  EXPECT_LE(r.light_map_bytes, 64u * 1024u);
  EXPECT_GT(r.passes, 32u);  // light passes on top of ambient and albedo
}

TEST_F(LightMaps, MemoryBudgetHoldsAndTheUsesPastItGoPerPixel) {
  // Over their orbits goal_room_orbit's six lights take about 135 KiB of
  // maps unbounded (quadrants; no spots: no cookies either). Under a 16 KiB
  // budget the maps stay within it and the uses it refuses are lit per
  // pixel, so the image is as close to the reference as unbounded.
  const Scene scene = load("tests/scenes/goal_room_orbit.json");
  for (const Method m : {Method::accumulate, Method::multi, Method::automatic}) {
    RendererDesc d = test::sized(320, 192);
    d.maps.budget = 16u << 20;
    const test::MethodRun unbounded = run(scene, m, d);
    d.maps.budget = 16u * 1024u;
    const test::MethodRun r = run(scene, m, d);
    test::printRun(methodName(m), r);
    EXPECT_GT(unbounded.light_map_bytes, 64u * 1024u) << methodName(m);
    EXPECT_LE(r.light_map_bytes, 16u * 1024u) << methodName(m);
    EXPECT_GT(r.light_map_bytes, 0u) << methodName(m);
    EXPECT_LE(r.err.p999, std::max(unbounded.err.p999, 2)) << methodName(m);
    EXPECT_LE(r.err.max, std::max(unbounded.err.max, 4)) << methodName(m);
  }
}

TEST_F(LightMaps, PastTheBudgetUsesReadHalfSizeSparesNotPerPixelPasses) {
  // docs/map_sizes.md, "Spare maps": goal_room_orbit's full-size maps over
  // its orbits are twice the default budget. Without spares the uses past
  // it are lit per pixel (a fifth pass over the room in most frames); with
  // them the maps that serve fewest uses give way to half-size ones whose
  // filtering model stays within LightMapCache::kSpareLevels, so fewer
  // uses are refused and fewer frames draw a per-pixel pass, within the
  // same budget and the same bound against the reference.
  const Scene scene = load("tests/scenes/goal_room_orbit.json");
  struct Orbit {
    std::uint64_t refused = 0, spared = 0;
    int pixel_passes = 0, frame0_pixel_passes = 0, halves = 0;
    std::size_t bytes = 0, budget = 0;
  };
  const auto orbit = [&](bool spares) {
    RendererDesc d = test::sized(320, 192);
    d.maps.no_spares = !spares;
    Orbit o;
    auto r = Renderer::create(display(), scene, d);
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r.ok()) return o;
    for (int f = 0; f < 400; f += 20) {
      EXPECT_TRUE((*r)->render(Method::multi, f).ok());
      for (const PlannedPass& p : (*r)->lastPlan()->passes) {
        o.pixel_passes += p.kind == PassKind::pixel;
        if (f == 0) o.frame0_pixel_passes += p.kind == PassKind::pixel;
      }
    }
    const LightMapCache* maps = (*r)->lightMaps();
    o.refused = maps->refused();
    o.spared = maps->spared();
    o.bytes = (*r)->lightMapBytes();
    o.budget = maps->budget();
    for (const LightMapCache::Entry& e : maps->entries()) o.halves += e.size == maps->size() / 2;
    // Each spare serves a use that the half size filters (mapCanDraw's test).
    SceneFrame now(scene);
    now.update(0);
    for (std::size_t s = 0; s < scene.surfaces.size(); ++s)
      for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        const LightOnSurface p =
            placeLight(scene.surfaces[s], now.surfaceFrame(s), scene.lights[l], now.position(l), now.cutoff());
        if (!p.lit) continue;
        const glm::dvec3 b = p.brightness * scene.materials[scene.surfaces[s].material].base_color;
        if (maps->useOf(p.mix, p.needed_u, b, p.dim).spare >= 0) {
          EXPECT_TRUE(mapFiltersAt(p.mix, p.needed_u, b, maps->size() / 2, maps->desc().lattice_steps, p.dim));
        }
      }
    return o;
  };
  const Orbit with = orbit(true), without = orbit(false);
  std::printf("goal_room_orbit, 20 frames of multi: refused %llu and %d pixel passes with spares (%llu spared), %llu and %d without\n",
              (unsigned long long)with.refused, with.pixel_passes, (unsigned long long)with.spared,
              (unsigned long long)without.refused, without.pixel_passes);
  EXPECT_EQ(without.spared, 0u);
  EXPECT_EQ(without.halves, 0);
  EXPECT_GT(with.spared, 0u);
  EXPECT_GT(with.halves, 0);
  EXPECT_LT(with.refused, without.refused);
  EXPECT_LT(with.pixel_passes, without.pixel_passes);
  EXPECT_LE(with.bytes, with.budget);
  // The first frame: none on x86-64 with f16 maps, one without spares;
  // aarch64's llvmpipe rounds the maps' choice otherwise (73 uses refused
  // with spares, 123 without: one pixel pass at frame 0 either way).
  EXPECT_LE(with.frame0_pixel_passes, without.frame0_pixel_passes);
  RendererDesc d = test::sized(320, 192);
  const test::MethodRun run_ = run(scene, Method::multi, d);
  test::printRun("goal_room_orbit multi, spares", run_);
  EXPECT_LE(run_.err.p999, 3 + test::referenceRoundingP999(run_));
  EXPECT_LE(run_.light_map_bytes, with.budget);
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
// without 2x overbright. Larger maps must not be worse than the smallest
// that draws the light from a map (below that it is drawn per pixel: its
// filtering passes what mapCanDraw allows).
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
          if (def && first < 0 && r.fallback_passes == 0) first = r.err.max;
          if (def && size == 256) last = r.err.max;
        }
    ASSERT_GE(first, 0) << name << ": no size drew from a map";
    EXPECT_LE(last, first) << name;
  }
}

}  // namespace

namespace {

// Where light maps must not break: each case has an expected result.
class LightMapEdges : public LightMaps {
 protected:
  // A 10 x 10 floor seen from above at an angle, one light, ambient 0.05.
  static Scene floorWith(const Light& l, double size = 10) {
    Scene s = test::fullScreenQuad({0.85, 0.85, 0.85});
    s.surfaces[0].quad = {{-size / 2, 0, size / 2}, {size, 0, 0}, {0, 0, -size}};
    s.camera.position = {0, 6, 6};
    s.camera.target = {0, 0, 0};
    s.camera.fov_y_deg = 60;
    s.camera.far = 5000;
    s.ambient = {0.05, 0.05, 0.05};
    s.lights = {l};
    return s;
  }
  static Light point(glm::dvec3 pos, glm::dvec3 color, glm::dvec3 att = {0, 0, 1}) {
    Light l;
    l.position = pos;
    l.color = color;
    l.attenuation = att;
    return l;
  }
  test::MethodRun both(const Scene& s, const char* what) {
    test::MethodRun last;
    for (Method m : {Method::accumulate, Method::modulate}) {
      last = run(s, m);
      char line[96];
      std::snprintf(line, sizeof line, "%s %s", what, methodName(m));
      test::printRun(line, last);
    }
    return last;
  }
};

// modulate cannot exceed albedo (it multiplies by at most 1): where the
// reference saturates past albedo, modulate must show albedo, and match
// the reference elsewhere.
int modulateCapError(const test::MethodRun& r, int albedo_level) {
  int worst = 0;
  for (size_t i = 0; i < r.image.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int(r.image.rgba[i + c]) -
                                       std::min(int(r.reference.rgba[i + c]), albedo_level)));
  return worst;
}

constexpr int kAlbedoLevel = 217;  // round(0.85 * 255)

TEST_F(LightMapEdges, LightJustAboveThePlane) {
  const Scene s = floorWith(point({0.3, 0.01, 0.2}, {1, 1, 1}));
  const test::MethodRun acc = run(s, Method::accumulate);
  test::printRun("h = 0.01 accumulate", acc);
  EXPECT_LE(acc.err.p999, 2);
  EXPECT_LE(acc.err.max, 4);
  const test::MethodRun mod = run(s, Method::modulate);
  EXPECT_LE(modulateCapError(mod, kAlbedoLevel), 4);
}

TEST_F(LightMapEdges, LightOnOrBehindThePlaneGetsNoPass) {
  Scene dark = floorWith(point({0, 1, 0}, {1, 1, 1}));
  dark.lights.clear();
  for (double h : {0.0, -0.1}) {
    const Scene s = floorWith(point({0.3, h, 0.2}, {1, 1, 1}));
    for (Method m : {Method::accumulate, Method::modulate}) {
      const test::MethodRun lit = run(s, m), none = run(dark, m);
      EXPECT_EQ(lit.passes, none.passes) << "h " << h << " " << methodName(m);
      EXPECT_TRUE(lit.image.rgba == none.image.rgba) << "h " << h << " " << methodName(m);
      EXPECT_LE(lit.err.max, 1);
    }
  }
}

TEST_F(LightMapEdges, FarLightWithAFootprintLargerThanTheSurface) {
  const Scene s = floorWith(point({0.3, 50, 0.2}, {1200, 1200, 1200}));
  const test::MethodRun acc = run(s, Method::accumulate), mod = run(s, Method::modulate);
  EXPECT_LE(acc.err.p999, 2);
  EXPECT_LE(acc.err.max, 4);
  EXPECT_LE(mod.err.p999, 3);  // one light plus ambient, E < 1
  EXPECT_LE(mod.err.max, 4);
}

TEST_F(LightMapEdges, SurfaceFarLargerThanTheFootprintIsUnlitOutsideIt) {
  const Light l = point({0.3, 1, 0.2}, {0.5, 0.5, 0.5});
  const Scene s = floorWith(l, 1000);
  Scene dark = s;
  dark.lights.clear();
  for (Method m : {Method::accumulate, Method::modulate}) {
    auto r = Renderer::create(display(), s, test::sized(400, 240));
    auto d = Renderer::create(display(), dark, test::sized(400, 240));
    ASSERT_TRUE(r.ok() && d.ok());
    ASSERT_TRUE((*r)->render(m, 0).ok());
    const Image lit = (*r)->readback();
    ASSERT_TRUE((*d)->render(m, 0).ok());
    const Image none = (*d)->readback();
    ASSERT_NE((*r)->lightMaps(), nullptr);
    ASSERT_EQ((*r)->lightMaps()->count(), 1);
    const double radius = footprintRadius(1.0, (*r)->lightMaps()->entries()[0].u);
    const CameraMatrices cm = cameraMatrices(s.camera, 400, 240);
    int outside = 0, inside = 0;
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 400; ++x) {
        auto hit = intersectScene(s, cm, pixelRay(cm, x, y, 400, 240));
        if (!hit) continue;
        const double r2 = glm::length(glm::dvec2(hit->p.x - 0.3, hit->p.z - 0.2));
        if (r2 > radius * 1.01) {
          ++outside;
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(lit.at(x, y)[c], none.at(x, y)[c]) << x << "," << y << " r " << r2 << " footprint " << radius << " " << methodName(m);
        } else if (r2 < radius * 0.5) {
          ++inside;
        }
      }
    EXPECT_GT(outside, 1000) << methodName(m);
    EXPECT_GT(inside, 100) << methodName(m);
  }
  const test::MethodRun acc = run(s, Method::accumulate);
  EXPECT_LE(acc.err.p999, 2);
  EXPECT_LE(acc.err.max, 4);
}

TEST_F(LightMapEdges, VeryBrightLightSaturatesLikeTheReference) {
  const Scene s = floorWith(point({0.3, 1, 0.2}, {50, 50, 50}));
  const test::MethodRun acc = run(s, Method::accumulate);
  EXPECT_LE(acc.err.p999, 2);
  EXPECT_LE(acc.err.max, 4);
  EXPECT_GT(std::count(acc.reference.rgba.begin(), acc.reference.rgba.end(), 255), 100000);
  const test::MethodRun mod = run(s, Method::modulate);
  EXPECT_LE(modulateCapError(mod, kAlbedoLevel), 4);
}

TEST_F(LightMapEdges, InfiniteInfluenceRadius) {
  const Scene s = floorWith(point({0.3, 2, 0.2}, {0.5, 0.4, 0.3}, {1, 0, 0}));
  EXPECT_TRUE(std::isinf(influenceRadius(s.lights[0])));
  const test::MethodRun acc = run(s, Method::accumulate), mod = run(s, Method::modulate);
  EXPECT_EQ(acc.passes, 3u);  // ambient, the light, albedo
  EXPECT_LE(acc.err.p999, 3 + test::referenceRoundingP999(acc));
  EXPECT_LE(acc.err.max, 6 + test::referenceRoundingMax(acc));
  EXPECT_LE(mod.err.p999, 3);
  EXPECT_LE(mod.err.max, 4);
}

TEST_F(LightMapEdges, SpotLightsFallBackToPerPixelAndAreCounted) {
  // One spot and three point lights; untextured, so hardware texture
  // filtering (not lighting) does not enter the error. The spot is summed
  // per pixel; the error is the point lights' (mixed attenuation).
  Scene s = load("tests/scenes/walls.json");
  for (Material& m : s.materials) m.texture.reset();
  for (Method m : {Method::accumulate, Method::modulate}) {
    const test::MethodRun r = run(s, m);
    EXPECT_GE(r.fallback_passes, 1u) << methodName(m);
    EXPECT_LE(r.fallback_passes, 3u) << methodName(m);
  }
  const test::MethodRun acc = run(s, Method::accumulate);
  test::printRun("walls.json accumulate (spot per pixel)", acc);
  EXPECT_LE(acc.err.p999, 3 + test::referenceRoundingP999(acc));
  EXPECT_LE(acc.err.max, 6 + test::referenceRoundingMax(acc));
}

// GLES2 devices without half-float textures: 8-bit maps, 8-bit framebuffer
// sums with adaptive headroom. Goals that hold there are asserted; the
// rest is measured (see the note) and must at least stay this side of it.
TEST_F(LightMapEdges, EightBitFallback) {
  auto other = [] {
    test::ScopedEnv off("LUCENT_DISABLE_EXTENSIONS",
                        "GL_EXT_color_buffer_half_float,GL_OES_texture_half_float,GL_OES_texture_half_float_linear");
    return Display::create();
  }();
  ASSERT_TRUE(other.ok()) << other.error().message;
  {
    const Scene floor = load("tests/scenes/lm_floor.json");  // outlives the renderer
    auto probe = Renderer::create(**other, floor, test::sized(64, 48));
    ASSERT_TRUE(probe.ok());
    ASSERT_TRUE((*probe)->render(Method::accumulate, 0).ok());
    EXPECT_FALSE((*probe)->usesLightBuffer());
  }
  auto measure = [&](const Scene& s, const char* what) {
    test::MethodRun r = test::runAgainstReference(**other, s, Method::accumulate, test::sized(800, 480));
    EXPECT_TRUE(r.ok) << r.error;
    test::printRun(what, r);
    return r;
  };
  const test::MethodRun mixed = measure(load("tests/scenes/lm_room_mixed.json"), "8-bit lm_room_mixed");
  EXPECT_LE(mixed.err.p999, 3);
  EXPECT_LE(mixed.err.max, 6);
  const test::MethodRun one = measure(load("tests/scenes/lm_room_one.json"), "8-bit lm_room_one");
  EXPECT_LE(one.err.p999, 2);
  EXPECT_LE(one.err.max, 4);
  EXPECT_EQ(one.light_maps, 1);
  // l8 at its default size (256) or a smaller tier where its light allows:
  // here 128, a quarter of the bytes, at the accuracy above.
  EXPECT_LE(one.light_map_bytes, 256u * 256u);
  EXPECT_GE(one.light_map_bytes, 64u * 64u);
  measure(load("tests/scenes/lm_floor.json"), "8-bit lm_floor (no bound)");
  measure(load("tests/scenes/lm_room_32.json"), "8-bit lm_room_32 (no bound)");
  measure(floorWith(point({0.3, 1, 0.2}, {50, 50, 50})), "8-bit very bright (no bound)");
  other->reset();
  ASSERT_TRUE(display().makeCurrent().ok());
}

}  // namespace
