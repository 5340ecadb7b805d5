// The planned methods (multi, merged, auto) against the reference, and
// footprint clipping. Goldens are always the reference's own output.
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "assets/profile_file.hpp"
#include "assets/scene_file.hpp"
#include "support/plan_checks.hpp"
#include "support/gl_fixture.hpp"
#include "support/method_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class Planned : public test::MethodTest {
 protected:
  // A batched scene against its tiles (docs/planner.md, "Batches"): the
  // fades' error gone, the batch within the target where the tiles are
  // not, and within the plan's estimate.
  void expectBatchBeatsTiles(const Scene& s, const RendererDesc& d, double estimated, const std::string& what) {
    const test::MethodRun batched = run(s, Method::automatic, d);
    RendererDesc tiled_desc = d;
    tiled_desc.batches = false;
    const test::MethodRun tiled = run(s, Method::automatic, tiled_desc);
    test::printRun((what + ", batched").c_str(), batched);
    test::printRun((what + ", in tiles").c_str(), tiled);
    EXPECT_LE(batched.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(batched)) << what;
    EXPECT_LT(batched.err.max, tiled.err.max) << what;
    EXPECT_LE(batched.err.max, estimated + test::referenceRoundingMax(batched)) << what;
  }
};

TEST_F(Planned, GoalScenesStayWithinTheTarget) {
  // The issue's target: 99.9th percentile <= 3 levels against the reference
  // (measured on x86 llvmpipe; see test::kCrossArchLevels in support/method_compare.hpp).
  struct Case {
    const char* file;
    Method method;
    int frame;
  };
  for (const Case& c : {Case{"tests/scenes/goal_floor_32.json", Method::automatic, 0},
                        Case{"tests/scenes/goal_floor_32.json", Method::automatic, 17},
                        Case{"tests/scenes/goal_floor_32.json", Method::multi, 17},
                        Case{"tests/scenes/goal_room_static.json", Method::merged, 0},
                        Case{"tests/scenes/goal_room_static.json", Method::automatic, 0},
                        Case{"tests/scenes/goal_room_orbit.json", Method::automatic, 33},
                        Case{"tests/scenes/lm_room_32.json", Method::automatic, 0},
                        Case{"tests/scenes/lm_room_mixed.json", Method::automatic, 0},
                        Case{"tests/scenes/walls.json", Method::automatic, 0},
                        // tiled (docs/planner.md, "Tiles")
                        Case{"tests/scenes/tile_floor_32.json", Method::automatic, 0},
                        Case{"tests/scenes/tile_floor_32.json", Method::multi, 29}}) {
    const test::MethodRun r = run(load(c.file), c.method, test::sized(800, 480), c.frame);
    char what[256];
    std::snprintf(what, sizeof what, "%s %s f%d", c.file, methodName(c.method), c.frame);
    test::printRun(what, r);
    EXPECT_LE(r.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(r)) << what;
    EXPECT_LE(r.err.max, 6 + test::referenceRoundingMax(r)) << what;
  }
}

TEST_F(Planned, ANearLightsFarFieldMergesAndItsNearFieldIsDrawnPerPixel) {
  // docs/planner.md, "Near lights": the all-static room with a light 0.05
  // over the floor. The floor stays merged; that light's near field is one
  // per-pixel pass over a small part of the floor, and the two halves of
  // it (merged and per pixel) add up to the reference.
  const Scene s = load("tests/scenes/goal_room_low_light.json");
  for (Method m : {Method::automatic, Method::merged}) {
    const RendererDesc d = test::sized(800, 480);
    const test::MethodRun r = run(s, m, d);
    test::printRun(methodName(m), r);
    EXPECT_LE(r.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(r)) << methodName(m);
    EXPECT_LE(r.err.max, 6 + test::referenceRoundingMax(r)) << methodName(m);
    auto rr = Renderer::create(display(), s, d);
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->render(m, 0).ok());
    const Plan& p = *(*rr)->lastPlan();
    const SurfacePlan& floor = p.surfaces[0];
    EXPECT_EQ(floor.kind, PassKind::merged) << methodName(m);
    int near = 0;
    for (int i = floor.first_pass; i < floor.first_pass + floor.pass_count; ++i) {
      const PlannedPass& pass = p.passes[i];
      for (int k = 0; k < pass.count; ++k) {
        const PlannedLight& l = p.lights[pass.first + k];
        if (l.window >= 0.f) continue;
        ++near;
        EXPECT_EQ(pass.kind, PassKind::pixel);
        EXPECT_LT((pass.hi.x - pass.lo.x) * (pass.hi.y - pass.lo.y), 0.05) << methodName(m);
      }
    }
    EXPECT_EQ(near, 1) << methodName(m);
  }
}

TEST_F(Planned, LightsTheLatticeMissesGoPerPixelUnlessAutosTargetAllowsThem) {
  // A nearly constant attenuation with a small quadratic share sits where
  // the 16-step lattice fits worst, more than kMapPixelLevels off: multi
  // draws the floor per pixel, auto merges the light (redone each frame,
  // cheaper than that per-pixel pass: Planner.AMovingLightMerges...), and
  // neither from the map; the measurements agree.
  const Scene s = load("tests/scenes/lm_long_tail.json");
  for (int frame : {0, 40}) {
    Planner multi(s, [] { PlanDesc d; d.method = Method::multi; return d; }());
    Planner automatic(s, PlanDesc{});
    const SurfacePlan& m = multi.update(frame).surfaces[0];
    const SurfacePlan& a = automatic.update(frame).surfaces[0];
    EXPECT_EQ(m.kind, PassKind::pixel);
    EXPECT_EQ(a.kind, PassKind::merged);
    EXPECT_LE(a.estimated_error, 3.0);
    for (Method method : {Method::multi, Method::automatic, Method::accumulate}) {
      const test::MethodRun r = run(s, method, test::sized(800, 480), frame);
      test::printRun(methodName(method), r);
      EXPECT_LE(r.err.p999, 3) << methodName(method);
      EXPECT_LE(r.err.max, 6) << methodName(method);
    }
  }
  // A looser target keeps the cheaper multi pass, and the renderer's plan
  // (8-bit maps on a GLES2-minimum device) says what that misses.
  RendererDesc loose = test::sized(800, 480);
  loose.error_target = 5;
  auto renderer = Renderer::create(display(), s, loose);
  ASSERT_TRUE(renderer.ok());
  ASSERT_TRUE((*renderer)->render(Method::automatic, 0).ok());
  const SurfacePlan& lp = (*renderer)->lastPlan()->surfaces[0];
  EXPECT_EQ(lp.kind, PassKind::map);
  EXPECT_GT(lp.estimated_error, 3.0);
  const test::MethodRun r = run(s, Method::automatic, loose, 0);
  test::printRun("lm_long_tail auto, target 5", r);
  EXPECT_GT(r.err.p999, 3);
  EXPECT_LE(r.err.p999, lp.estimated_error);
}

TEST_F(Planned, ALightTheMapsCannotDrawIsDrawnFromARadialTableOnSoftpipesProfile) {
  // docs/planner.md, "Tables on a plane": on softpipe's profile at
  // 320 x 192, auto draws lm_long_tail's floor from one radial table pass
  // (Planner.ALightTheMapsCannotDrawTakesARadialTable...); it measures
  // within the target. Where tables are 8-bit (no half-float textures) the
  // light is too bright for them and auto keeps its other plan.
  const Scene s = load("tests/scenes/lm_long_tail.json");
  auto softpipe = assets::loadProfile(test::sourcePath("docs/profiles/softpipe.json"));
  ASSERT_TRUE(softpipe.ok()) << softpipe.error().message;
  RendererDesc d = test::sized(320, 192);
  d.costs = *softpipe;
  const bool f16 = display().caps().hasExtension("GL_OES_texture_half_float_linear");
  for (int frame : {0, 40}) {
    auto renderer = Renderer::create(display(), s, d);
    ASSERT_TRUE(renderer.ok()) << renderer.error().message;
    ASSERT_TRUE((*renderer)->render(Method::automatic, frame).ok());
    const SurfacePlan& floor = (*renderer)->lastPlan()->surfaces[0];
    if (f16) {
      EXPECT_EQ(floor.kind, PassKind::radial) << frame;
    }
    EXPECT_LE(floor.estimated_error, 3.0) << frame;
    const test::MethodRun r = run(s, Method::automatic, d, frame);
    test::printRun("lm_long_tail auto, softpipe's profile", r);
    EXPECT_LE(r.err.p999, 3) << frame;
    EXPECT_LE(r.err.max, 6) << frame;
  }
}

// Corpus seed 5006's floor and its two bright lights: each far past white
// at its foot, 3.5 apart (one_place: three of the brighter one, at its place).
Scene twoLightsPastWhite(bool one_place) {
  const char* text = R"({"version": 1,
    "camera": {"position": [2.661888, 3.113728, 2.494147], "target": [-0.7629247, 0.2371692, -0.8728244],
               "fov_y_deg": 73.02225, "near": 0.02116366, "far": 21.16366},
    "ambient": [0.02417522, 0.02389449, 0.02498783],
    "materials": {"m1": {"base_color": [0.8100461, 0.5015463, 0.6308972]}},
    "lights": [
      {"type": "point", "color": [1037.049, 1968.83, 1186.318], "attenuation": [0.009953293, 2.675588, 19.49228],
       "position": [1.790948, 1.424292, -0.173094], "static": true},
      {"type": "point", "color": [94.35781, 94.35781, 94.35781], "attenuation": [0.05439738, 4.494278, 15.5844],
       "position": [-1.734072, 0.4509139, 0.1483497], "static": true}],
    "surfaces": [{"material": "m1", "quad": {"origin": [-3.265, 0, 3.265], "u": [6.529999, 0, 0],
                                             "v": [0, 0, -6.529999]}}]})";
  auto scene = assets::parseScene(text, "twoLightsPastWhite");
  EXPECT_TRUE(scene.ok());
  Scene s = scene.value();
  if (one_place) s.lights = {s.lights[0], s.lights[0], s.lights[0]};
  return s;
}

TEST_F(Planned, LeftOversOfLightsPastWhiteCountWhereTheyMeet) {
  // docs/accuracy.md, "The estimate": summed at one pixel, the two
  // lights' largest left-overs took the estimate to 4 and auto drew the
  // floor per pixel; where they fall they meet within the target, and the
  // maps measure within it.
  const Scene s = twoLightsPastWhite(false);
  Planner automatic(s, PlanDesc{});
  const SurfacePlan floor = automatic.update(0).surfaces[0];
  EXPECT_EQ(floor.kind, PassKind::map);
  EXPECT_LE(floor.estimated_error, 3.0);
  for (Method m : {Method::automatic, Method::multi}) {
    const test::MethodRun r = run(s, m, test::sized(800, 480));
    test::printRun(methodName(m), r);
    EXPECT_LE(r.err.p999, floor.estimated_error + test::kCrossArchLevels + test::referenceRoundingP999(r)) << methodName(m);
  }
  // Three of the brighter light at one place: their left-overs meet at
  // every pixel, so where they meet they stay past the target and auto
  // draws them per pixel (multi's estimate, their plain sum, is past it too).
  const Scene same = twoLightsPastWhite(true);
  Planner together(same, [] { PlanDesc d; d.method = Method::multi; return d; }());
  EXPECT_GT(together.update(0).surfaces[0].estimated_error, 3.0);
  Planner together_auto(same, PlanDesc{});
  EXPECT_EQ(together_auto.update(0).surfaces[0].kind, PassKind::pixel);
}

TEST_F(Planned, AutoChoosesByItsCosts) {
  // The demo's three lights (static, orbiting, spot): all of a surface's
  // lights fit one multi pass folded into its base, which costs less than
  // merging the static one and drawing the rest in a pass beside it (that
  // plan measured 3.20x unlit against multi's 2.69x, one run). The spot (a
  // cookie, two slots) is in the floor's pass only, where its cone meets a
  // surface. The goal room's six static lights stay merged, the floor's 32
  // moving lights stay in multi passes.
  const Scene demo = load("assets/scenes/demo.json");
  PlanDesc d;
  d.reference_lights_per_pass = 8;
  Planner p(demo, d);
  const Plan& dp = p.update(0);
  int spot_passes = 0;
  for (const SurfacePlan& sp : dp.surfaces) {
    EXPECT_EQ(sp.kind, PassKind::map);
    ASSERT_EQ(sp.pass_count, 1);
    const PlannedPass& all = dp.passes[std::size_t(sp.first_pass)];
    EXPECT_EQ(all.kind, PassKind::map);
    spot_passes += all.spots;
    if (all.spots > 0) {
      EXPECT_EQ(demo.lights[std::size_t(dp.lights[std::size_t(all.first)].light)].type, LightType::spot);
    }
  }
  EXPECT_EQ(spot_passes, 1);
  // (A planner keeps its scene by reference: these outlive them.)
  const Scene room_scene = load("tests/scenes/goal_room_static.json");
  const Scene floor_scene = load("tests/scenes/goal_floor_32.json");
  Planner room(room_scene, d);
  for (const SurfacePlan& sp : room.update(0).surfaces) EXPECT_EQ(sp.kind, PassKind::merged);
  Planner floor(floor_scene, d);
  EXPECT_EQ(floor.update(0).surfaces[0].kind, PassKind::map);
  const test::MethodRun r = run(demo, Method::automatic);
  test::printRun("demo auto", r);
  EXPECT_EQ(r.passes, 4u);  // one multi pass per surface, folded into its base
  // 2 / 3 here, 3 / 4 on the GLES2-minimum rerun (8-bit maps), 4 / 6 on
  // aarch64 (its merge, see test::kCrossArchLevels).
  EXPECT_LE(r.err.p999, 3 + test::kCrossArchLevels);
  EXPECT_LE(r.err.max, 5 + test::kCrossArchLevels);
}

TEST_F(Planned, AutoPicksPerSurface) {
  // Static point lights merge; orbiting ones go to multi.
  const Scene still = load("tests/scenes/goal_room_static.json");  // outlives the renderer
  auto r = Renderer::create(display(), still, test::sized(400, 240));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  for (const SurfacePlan& sp : (*r)->lastPlan()->surfaces) EXPECT_EQ(sp.kind, PassKind::merged);
  // One pass per surface; in 8-bit merges (the GLES2-minimum rerun) the
  // tiled floor's E merge keeps a light whose peak would sum past its
  // headroom in a pass of its own (docs/planner.md, "Merges in 8 bits").
  EXPECT_EQ((*r)->frameCounters().passes, (*r)->mergedHalfFloat() ? 4u : 5u);
  const Scene moving = load("tests/scenes/goal_room_orbit.json");
  // Its maps over every orbit pass the default memory budget, which sends
  // some of the lights per pixel (LightMaps.MemoryBudget*): not the choice
  // this tests.
  RendererDesc unbounded = test::sized(400, 240);
  unbounded.maps.budget = 16u << 20;
  auto o = Renderer::create(display(), moving, unbounded);
  ASSERT_TRUE(o.ok());
  ASSERT_TRUE((*o)->render(Method::automatic, 0).ok());
  for (const SurfacePlan& sp : (*o)->lastPlan()->surfaces) EXPECT_EQ(sp.kind, PassKind::map);
  EXPECT_EQ((*o)->mergesLastFrame(), 0);
}

TEST_F(Planned, StaticLightsMergeOnceMovingOnesEveryFrame) {
  const Scene still = load("tests/scenes/goal_room_static.json");
  auto r = Renderer::create(display(), still, test::sized(400, 240));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::merged, 0).ok());
  EXPECT_EQ((*r)->mergesLastFrame(), 4);
  const std::uint64_t first_draws = (*r)->frameCounters().draw_calls;
  for (int f = 1; f < 4; ++f) {
    ASSERT_TRUE((*r)->render(Method::merged, f).ok());
    EXPECT_EQ((*r)->mergesLastFrame(), 0) << f;
  }
  EXPECT_LT((*r)->frameCounters().draw_calls, first_draws);
  EXPECT_EQ((*r)->frameCounters().passes, (*r)->mergedHalfFloat() ? 4u : 5u);  // as in AutoPicksPerSurface
  EXPECT_GT((*r)->mergedBytes(), 0u);
  EXPECT_LE((*r)->mergedBytes(), kDefaultMergeBudgetBytes);

  const Scene moving = load("tests/scenes/goal_room_orbit.json");
  auto m = Renderer::create(display(), moving, test::sized(400, 240));
  ASSERT_TRUE(m.ok());
  for (int f = 0; f < 3; ++f) {
    ASSERT_TRUE((*m)->render(Method::merged, f).ok());
    EXPECT_EQ((*m)->mergesLastFrame(), 4) << f;
  }
  // A colour change re-merges what that light reaches.
  Scene changed = still;
  auto c = Renderer::create(display(), changed, test::sized(400, 240));
  ASSERT_TRUE(c.ok());
  ASSERT_TRUE((*c)->render(Method::merged, 0).ok());
  changed.lights[1].color *= 0.5;
  ASSERT_TRUE((*c)->render(Method::merged, 1).ok());
  EXPECT_GT((*c)->mergesLastFrame(), 0);
}

TEST_F(Planned, AStillLightMergesAndLeavesTheMergeWhenItMoves) {
  // goal_room_still: five static lights and one that never moves but is
  // not flagged static. auto merges it after kStillFrames frames, redoes
  // the merges it is in when it moves, and stays within the target.
  Scene s = load("tests/scenes/goal_room_still.json");
  auto r = Renderer::create(display(), s, test::sized(200, 120));
  ASSERT_TRUE(r.ok());
  Renderer& rr = **r;
  ASSERT_TRUE(rr.render(Method::automatic, 0).ok());
  EXPECT_GT(rr.mergesLastFrame(), 0);  // the static lights
  for (int f = 1; f < kStillFrames; ++f) {
    ASSERT_TRUE(rr.render(Method::automatic, f).ok());
    EXPECT_EQ(rr.mergesLastFrame(), 0) << f;
  }
  ASSERT_TRUE(rr.render(Method::automatic, kStillFrames).ok());
  EXPECT_GT(rr.mergesLastFrame(), 0);  // it joins
  const auto lightsMerged = [&] {
    int n = 0;
    const Plan& p = *rr.lastPlan();
    for (const SurfacePlan& sp : p.surfaces)
      if (sp.kind == PassKind::merged) n += p.passes[sp.first_pass].count;
    return n;
  };
  const int with_it = lightsMerged();
  const auto measure = [&](int frame) {
    EXPECT_TRUE(rr.render(Method::reference, frame).ok());
    const Image want = rr.readback();
    std::vector<std::uint8_t> covered;
    rr.countFragments(&covered);
    EXPECT_TRUE(rr.render(Method::automatic, frame).ok());
    return compareImages(rr.readback(), want, covered);
  };
  const ImageError merged = measure(kStillFrames + 1);
  EXPECT_LE(merged.p999, 3 + test::kCrossArchLevels);
  s.lights[0].position += glm::dvec3(0.3, 0, 0);  // the app moves it
  ASSERT_TRUE(rr.render(Method::automatic, kStillFrames + 2).ok());
  EXPECT_GT(rr.mergesLastFrame(), 0);  // it leaves
  EXPECT_LT(lightsMerged(), with_it);
  const ImageError moved = measure(kStillFrames + 3);
  EXPECT_LE(moved.p999, 3 + test::kCrossArchLevels);
}

TEST_F(Planned, EightBitMergesShareOneTargetGivenBackWhenIdle) {
  // 8-bit merges render into one shared target and are copied into their
  // surface's texture; a frame without merges gives the target back, and a
  // later re-merge (here a colour change) makes it again and stays right.
  Scene s = load("tests/scenes/goal_room_static.json");
  auto r = Renderer::create(display(), s, test::sized(800, 480));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::merged, 0).ok());
  const std::size_t with_target = (*r)->lastPlan()->totals.merged_bytes;
  EXPECT_EQ((*r)->mergedBytes(), with_target);
  ASSERT_TRUE((*r)->render(Method::merged, 1).ok());
  EXPECT_EQ((*r)->mergesLastFrame(), 0);
  std::size_t textures = 0, w = 0, h = 0;
  for (const SurfacePlan& sp : (*r)->lastPlan()->surfaces) {
    textures += std::size_t(sp.merged_width) * sp.merged_height * 4;
    w = std::max<std::size_t>(w, sp.merged_width), h = std::max<std::size_t>(h, sp.merged_height);
  }
  EXPECT_EQ(with_target, textures + w * h * 4);
  EXPECT_EQ((*r)->mergedBytes(), textures);

  s.lights[0].color *= 0.5;
  ASSERT_TRUE((*r)->render(Method::merged, 2).ok());
  EXPECT_GT((*r)->mergesLastFrame(), 0);
  EXPECT_GT((*r)->mergedBytes(), textures);
  const render::Image got = (*r)->readback();
  ASSERT_TRUE((*r)->render(Method::reference, 2).ok());
  const render::Image want = (*r)->readback();
  std::vector<std::uint8_t> covered;
  (*r)->countFragments(&covered);
  const render::ImageError err = render::compareImages(got, want, covered);
  EXPECT_LE(err.p999, 3 + test::kCrossArchMergeLevels);
  EXPECT_LE(err.max, 6);
}

TEST_F(Planned, IrradianceMergesInHalfFloatAndEightBit) {
  // A floor texture repeated 2.5 times cannot align with merged texels: the
  // merge holds E and the draw multiplies by the texture. RGBA16F renders in
  // place; RGBA8 goes through the shared target over the headroom.
  Scene s = load("tests/scenes/goal_room_static.json");
  s.surfaces[0].uv_scale = {2.5, 2.5};
  for (const bool f16 : {true, false}) {
    RendererDesc d = test::sized(800, 480);
    d.merged_f16 = f16;
    auto r = Renderer::create(display(), s, d);
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE((*r)->render(Method::merged, 0).ok());
    EXPECT_FALSE((*r)->lastPlan()->surfaces[0].merged_albedo);
    EXPECT_TRUE((*r)->lastPlan()->surfaces[1].merged_albedo);
    EXPECT_EQ((*r)->mergedHalfFloat(), f16 && display().caps().half_float_target &&
                                           display().caps().hasExtension("GL_OES_texture_half_float_linear"));
    const test::MethodRun run_ = run(s, Method::merged, d);
    test::printRun(f16 ? "E merge, RGBA16F" : "E merge, RGBA8", run_);
    EXPECT_LE(run_.err.p999, 3 + test::kCrossArchMergeLevels);
    EXPECT_LE(run_.err.max, 6);
  }
}

TEST_F(Planned, MergedTexturesFollowTheOnScreenSize) {
  // At 800x480 the tiled floor holds albedo x E at its texture's texels
  // (128 x 4 + the ring); at 80x48 that would be far finer than the screen,
  // so it holds E at its on-screen size, and the walls shrink too.
  const Scene s = load("tests/scenes/goal_room_static.json");
  PlanDesc big, small;
  small.width = 80, small.height = 48;
  Planner pb(s, big), ps(s, small);
  const Plan& b = pb.update(0);
  const Plan& m = ps.update(0);
  EXPECT_TRUE(b.surfaces[0].merged_albedo);
  EXPECT_EQ(b.surfaces[0].merged_width, 514);
  EXPECT_FALSE(m.surfaces[0].merged_albedo);
  EXPECT_LE(m.surfaces[0].merged_width, 256 + 2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(m.surfaces[i].kind, PassKind::merged);
    EXPECT_LE(m.surfaces[i].merged_width, b.surfaces[i].merged_width) << i;
  }
  EXPECT_LT(m.totals.merged_bytes, b.totals.merged_bytes / 4);
  // And the small frame still matches the reference.
  const test::MethodRun r = run(s, Method::merged, test::sized(80, 48));
  test::printRun("goal_room_static merged 80x48", r);
  EXPECT_LE(r.err.p999, 3 + test::kCrossArchMergeLevels);
}

TEST_F(Planned, TexelFetchesCountLookupsPerFragment) {
  // Each draw's fragments times its program's texture2D calls: one for
  // unlit and a baked merge, four for the reference (its albedo filtered in
  // the shader, in highp), K + 1 for a multi pass of K lights.
  const Scene room = load("tests/scenes/goal_room_static.json");
  // Its six mixes' maps pass the default light-map budget as 8-bit maps (the
  // GLES2-minimum rerun: 16 KiB quadrants each), which sends some lights per pixel:
  // not what this counts.
  RendererDesc d = test::sized(800, 480);
  d.maps.budget = 16u << 20;
  auto r = Renderer::create(display(), room, d);  // the floor's merge is baked
  ASSERT_TRUE(r.ok());
  const auto count = [&](Method m) {
    EXPECT_TRUE((*r)->render(m, 0).ok());
    const std::uint64_t fragments = (*r)->countFragments();
    return std::make_pair(fragments, (*r)->texelFetches());
  };
  const auto unlit = count(Method::unlit);
  EXPECT_EQ(unlit.second, unlit.first);
  const auto merged = count(Method::merged);
  EXPECT_EQ(merged.second, merged.first);
  const auto ref = count(Method::reference);
  EXPECT_EQ(ref.second, ((*r)->referenceHighp() ? 4u : 1u) * ref.first);
  // One multi pass of all six lights per wall, folded into the base pass.
  const auto multi = count(Method::multi);
  EXPECT_EQ(multi.second, 7u * multi.first);
}

TEST_F(Planned, OverTheMergeBudgetSurfacesFallBackToMulti) {
  const Scene s = load("tests/scenes/goal_room_static.json");
  RendererDesc d = test::sized(800, 480);
  d.merge_budget_bytes = 1u << 20;
  const test::MethodRun r = run(s, Method::merged, d);
  test::printRun("merged, 1 MiB budget", r);
  EXPECT_LE(r.err.p999, 3 + test::kCrossArchMergeLevels);
  auto rr = Renderer::create(display(), s, d);
  ASSERT_TRUE(rr.ok());
  ASSERT_TRUE((*rr)->render(Method::merged, 0).ok());
  int merged = 0, multi = 0;
  for (const SurfacePlan& sp : (*rr)->lastPlan()->surfaces)
    (sp.kind == PassKind::merged ? merged : multi) += 1;
  EXPECT_GT(merged, 0);
  EXPECT_GT(multi, 0);
  EXPECT_LE((*rr)->mergedBytes(), d.merge_budget_bytes);
}

TEST_F(Planned, FootprintClippingShadesFewerFragments) {
  const Scene s = load("tests/scenes/goal_floor_32.json");
  for (Method m : {Method::multi, Method::accumulate}) {
    RendererDesc whole = test::sized(800, 480);
    whole.clip = false;
    const test::MethodRun clipped = run(s, m), full = run(s, m, whole);
    std::printf("%s fragments: clipped %llu, whole surfaces %llu\n", methodName(m),
                (unsigned long long)clipped.fragments, (unsigned long long)full.fragments);
    EXPECT_LT(clipped.fragments, full.fragments) << methodName(m);
    if (m == Method::accumulate) {
      EXPECT_LT(clipped.fragments * 4, full.fragments) << "one light a pass";
    }
    EXPECT_LE(clipped.err.p999, 3) << methodName(m);
    EXPECT_LE(clipped.err.max, full.err.max + 1) << methodName(m) << ": clipping must not cost accuracy";
  }
}

TEST_F(Planned, MultiAppliesUpToSevenLightsAPass) {
  const Scene s = load("tests/scenes/lm_room_32.json");
  for (int k : {1, 3, 7}) {
    RendererDesc d = test::sized(400, 240);
    d.lights_per_pass = k;
    d.budget = 64;
    const test::MethodRun r = run(s, Method::multi, d);
    char what[64];
    std::snprintf(what, sizeof what, "lm_room_32 multi K=%d", k);
    test::printRun(what, r);
    // Fewer lights a pass means more 8-bit roundings in the framebuffer.
    EXPECT_LE(r.err.p999, (k == 7 ? 3 : 8) + test::referenceRoundingP999(r)) << k;
    auto rr = Renderer::create(display(), s, d);
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->render(Method::multi, 0).ok());
    const Plan& p = *(*rr)->lastPlan();
    for (const PlannedPass& pass : p.passes) EXPECT_LE(pass.count, k);
    EXPECT_EQ(p.totals.faded, 0);
  }
}

TEST_F(Planned, ManyLightsFadeWithinTheReportedBound) {
  // 2000 lights on one floor, budget 8 x 7: most fade; the image stays within
  // the plan's bound of the reference (plus a level of rounding per pass).
  // In tiles: batches would draw them all (the next test).
  const Scene s = test::manyLightFloor(2000, 0.004);
  RendererDesc d = test::sized(200, 120);
  d.batches = false;
  const test::MethodRun r = run(s, Method::automatic, d);
  auto rr = Renderer::create(display(), s, d);
  ASSERT_TRUE(rr.ok());
  ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
  const Plan& p = *(*rr)->lastPlan();
  std::printf("2000 lights: max %d p99.9 %d, bound %.1f levels, %d faded, %d passes, %d tiles\n", r.err.max,
              r.err.p999, p.totals.max_error_bound, p.totals.faded, p.totals.passes, p.totals.tiles);
  // Fading is what this tests: hundreds of (tile, light) pairs past their
  // tiles' budgets. Each light's footprint (planeReach: about 2.7 m from its
  // foot at its mean height and colour) is a small part of the 40 m floor, but
  // at 200 x 120 no tile is under 16 pixels, and 2000 of them crowd each.
  EXPECT_GT(p.totals.faded, 500);
  // The budget holds per tile (docs/planner.md, "Tiles"), or over the floor.
  const SurfacePlan& sp = p.surfaces[0];
  if (sp.tile_count == 0) {
    EXPECT_LE(sp.pass_count, kDefaultBudget);
  }
  for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) EXPECT_LE(p.tiles[t].pass_count, kDefaultBudget);
  EXPECT_LE(r.err.max, p.totals.max_error_bound + kDefaultBudget);
}

TEST_F(Planned, ADenseFloorBatchesItsLightsAndFadesNone) {
  // docs/planner.md, "Batches": the floor of the test above, where tiles
  // fade hundreds of (tile, light) pairs. Where the device sums light in
  // half floats, auto draws every light's footprint quad into the light
  // buffer instead, one draw a map, and adds albedo x the sum in one pass.
  const Scene s = test::manyLightFloor(2000, 0.004);
  const RendererDesc d = test::sized(200, 120);
  auto rr = Renderer::create(display(), s, d);
  ASSERT_TRUE(rr.ok());
  ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
  const Plan& p = *(*rr)->lastPlan();
  const SurfacePlan& sp = p.surfaces[0];
  if (!display().caps().half_float_target) {
    // No light buffer (the GLES2 minimums): tiles, as before.
    EXPECT_EQ(sp.kind, PassKind::map);
    GTEST_SKIP() << "no half-float render target: no batches (the floor is drawn in tiles)";
  }
  ASSERT_EQ(sp.kind, PassKind::batch);
  ASSERT_EQ(sp.pass_count, 1);
  const PlannedPass& batch = p.passes[sp.first_pass];
  EXPECT_EQ(batch.kind, PassKind::batch);
  EXPECT_EQ(batch.count, sp.reaching);  // every light that reaches the floor
  EXPECT_EQ(p.totals.faded, 0);
  EXPECT_EQ(p.totals.tiles, 0);
  // Its quads' vertex stream: 6 vertices of 10 floats a light, beside the
  // floor's own 12 (bufferBytes, the stats' buffer_bytes).
  EXPECT_EQ((*rr)->bufferBytes(), (12 + 6 * std::size_t(batch.count)) * 10 * sizeof(float));
  expectBatchBeatsTiles(s, d, sp.estimated_error, "2000 lights");
}

TEST_F(Planned, ASpotOverADenseFloorTakesItsOwnPassBesideTheBatch) {
  // docs/planner.md, "Batches": the floor of the test above with a bright
  // spot among its lights. The batch takes the point lights; the spot (a
  // cookie, which the batch's quads do not carry) is drawn in a pass of its
  // own, before the batch.
  Scene s = test::manyLightFloor(2000, 0.004);
  Light& spot = s.lights[0];
  spot.type = LightType::spot;
  spot.position = {0, 3, 0};
  spot.direction = {0, -1, 0};
  spot.cutoff_deg = 30;
  spot.exponent = 2;
  spot.color = glm::dvec3(0.6);
  const RendererDesc d = test::sized(200, 120);
  if (!display().caps().half_float_target) GTEST_SKIP() << "no half-float render target: no batches";
  auto rr = Renderer::create(display(), s, d);
  ASSERT_TRUE(rr.ok());
  ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
  const Plan& p = *(*rr)->lastPlan();
  test::expectSpotBesideBatch(p, 0);
  if (HasFatalFailure()) return;
  const SurfacePlan& sp = p.surfaces[0];
  expectBatchBeatsTiles(s, d, sp.estimated_error, "2000 lights and a spot");
}

TEST_F(Planned, BatchedSurfacesSideBySideEachReadOnlyTheirOwnLight) {
  // tile_small_2000 at 200 x 120 batches its floor and a wall, which meet
  // on screen: each clears its quads' box of the light buffer before its
  // quads, and its adding pass reads it only where it is seen.
  const Scene s = load("tests/scenes/tile_small_2000.json");
  const RendererDesc d = test::sized(200, 120);
  if (!display().caps().half_float_target) GTEST_SKIP() << "no half-float render target: no batches";
  auto rr = Renderer::create(display(), s, d);
  ASSERT_TRUE(rr.ok());
  ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
  int batched_surfaces = 0;
  for (const SurfacePlan& sp : (*rr)->lastPlan()->surfaces) batched_surfaces += sp.kind == PassKind::batch;
  EXPECT_GE(batched_surfaces, 2);
  const test::MethodRun r = run(s, Method::automatic, d);
  test::printRun("tile_small_2000 batched, 200x120", r);
  EXPECT_LE(r.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(r));
  EXPECT_LE(r.err.max, 6 + test::referenceRoundingMax(r));
}

TEST_F(Planned, ASaturatedSurfaceDrawsOnlyTheLightsThatSaturateIt) {
  // docs/planner.md, "Saturated surfaces": the floor under one bright light
  // draws only that light, and matches the reference's image of all 21
  // (the others cannot change a clamped pixel); below saturation all are
  // drawn, in more passes. At 4 the far corners are at 1.25: short of what
  // a map light needs, past what a light drawn per pixel does (with 8-bit
  // maps, on a GLES2-minimum device, it is drawn so, counted nearly whole,
  // and the rest dropped): within the unsaturated floor's bound either way.
  for (const Method m : {Method::automatic, Method::multi}) {
    const test::MethodRun bright = run(test::saturatedFloor(50), m);
    const test::MethodRun edge = run(test::saturatedFloor(4), m);
    const test::MethodRun dim = run(test::saturatedFloor(2), m);
    test::printRun(methodName(m), bright);
    test::printRun(methodName(m), edge);
    EXPECT_GT(bright.err.pixels, 50000u);  // the floor covers a quarter of the frame
    EXPECT_EQ(bright.err.max, 0) << methodName(m);
    EXPECT_LT(bright.passes, dim.passes) << methodName(m);
    EXPECT_LE(edge.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(edge)) << methodName(m);
    EXPECT_LE(dim.err.p999, 3 + test::kCrossArchLevels + test::referenceRoundingP999(dim)) << methodName(m);
  }
}

TEST_F(Planned, ASurfaceSaturatedInPartsMatchesTheReference) {
  // docs/planner.md, "Saturated surfaces": each half of the floor under its
  // own bright light draws those two lights alone, in fewer passes than the
  // dimmer floor's 22 lights, and matches the reference's image of all 22.
  for (const Method m : {Method::automatic, Method::multi}) {
    const test::MethodRun halves = run(test::saturatedHalves(600), m);
    const test::MethodRun dim = run(test::saturatedHalves(100), m);
    test::printRun(methodName(m), halves);
    EXPECT_GT(halves.err.pixels, 50000u);
    EXPECT_EQ(halves.err.max, 0) << methodName(m);
    EXPECT_LT(halves.passes, dim.passes) << methodName(m);
  }
}

TEST_F(Planned, AWhiteSurfaceIsItsBasePassAlone) {
  // docs/planner.md, "White surfaces": under auto a floor that its lights
  // take past 1 everywhere is drawn by its base pass alone (the ambient at
  // kWhiteAmbient) and matches the reference's image of all 21 lights:
  // white in each channel its base colour has, 0 in one it has not, over
  // any texels. Drawing its lights instead (white off) takes as many
  // passes or more (with 8-bit maps the bright light is drawn per pixel,
  // folded into the base pass: one either way).
  Scene magenta = test::saturatedFloor(4);
  magenta.materials[0].base_color = {0.8, 0, 0.8};
  Scene textured = test::saturatedFloor(8);  // its texels at 0.5 or more: 1.25 at the far corners
  auto image = std::make_shared<Image>(2, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      for (int c = 0; c < 3; ++c) image->at(x, y)[c] = std::uint8_t(128 + 40 * x + 30 * y + 10 * c);
  textured.materials[0].texture = image;
  const std::pair<const char*, Scene> cases[] = {{"floor", test::saturatedFloor(4)}, {"magenta", magenta}, {"textured", textured}};
  for (const auto& [name, s] : cases) {
    auto rr = Renderer::create(display(), s, test::sized(800, 480));
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
    EXPECT_TRUE((*rr)->lastPlan()->surfaces[0].white) << name;
    EXPECT_EQ((*rr)->lastPlan()->totals.passes, 0) << name;
    const test::MethodRun white = run(s, Method::automatic);
    RendererDesc off = test::sized(800, 480);
    off.white = false;
    const test::MethodRun lit = run(s, Method::automatic, off);
    test::printRun(name, white);
    EXPECT_GT(white.err.pixels, 50000u) << name;  // the floor covers a quarter of the frame
    EXPECT_EQ(white.err.max, 0) << name;
    EXPECT_LE(white.passes, lit.passes) << name;
  }
}

TEST_F(Planned, WhiteTilesAreTheirBasePassAlone) {
  // A tiled floor (2000 faint lights) under a bright light 4 over its
  // centre, which takes the floor within about 10 of it past 1: the tiles
  // there are white, their base pass alone. The image is as close to the
  // reference as the floor whose tiles draw their lights (white off), in
  // as many passes or fewer (fewer with float maps: with 8-bit ones the
  // bright light is per pixel, folded into each tile's base pass).
  Scene s = test::manyLightFloor(2000, 0.004);
  Light bright;
  bright.position = {0, 4, 0};
  bright.color = glm::dvec3(400);
  bright.attenuation = {0, 0, 1};
  s.lights.push_back(bright);
  RendererDesc d = test::sized(400, 240);
  d.batches = false;
  auto rr = Renderer::create(display(), s, d);
  ASSERT_TRUE(rr.ok());
  ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
  const Plan& p = *(*rr)->lastPlan();
  ASSERT_GT(p.surfaces[0].tile_count, 0);
  int white = 0;
  for (int t = p.surfaces[0].first_tile; t < p.surfaces[0].first_tile + p.surfaces[0].tile_count; ++t) {
    white += p.tiles[t].white;
    if (p.tiles[t].white) {
      EXPECT_EQ(p.tiles[t].pass_count, 0);
    }
  }
  EXPECT_GT(white, 0);
  EXPECT_LT(white, p.surfaces[0].tile_count);
  EXPECT_EQ(p.totals.white, white);
  const test::MethodRun tiles = run(s, Method::automatic, d);
  RendererDesc off = d;
  off.white = false;
  const test::MethodRun lit = run(s, Method::automatic, off);
  test::printRun("white tiles", tiles);
  test::printRun("lit tiles", lit);
  EXPECT_LE(tiles.err.p999, lit.err.p999);
  EXPECT_LE(tiles.err.max, lit.err.max);
  EXPECT_LE(tiles.passes, lit.passes);
  // With a merge under its tiles (a few of the faint lights static) the
  // merge is the base pass, drawn whole, and each white tile is added over
  // it (a white tile that drew nothing there left it dark: corpus seed 48,
  // p99.9 246).
  for (int i = 0; i < 40; ++i) s.lights[size_t(i)].is_static = true;
  auto mr = Renderer::create(display(), s, d);
  ASSERT_TRUE(mr.ok());
  ASSERT_TRUE((*mr)->render(Method::automatic, 0).ok());
  const Plan& mp = *(*mr)->lastPlan();
  ASSERT_EQ(mp.surfaces[0].kind, PassKind::merged);
  ASSERT_GT(mp.surfaces[0].tile_count, 0);
  EXPECT_GT(mp.totals.white, 0);
  const test::MethodRun merged = run(s, Method::automatic, d);
  const test::MethodRun merged_lit = run(s, Method::automatic, off);
  test::printRun("merged white tiles", merged);
  test::printRun("merged lit tiles", merged_lit);
  EXPECT_LE(merged.err.p999, merged_lit.err.p999);
  EXPECT_LE(merged.err.max, merged_lit.err.max);
}

}  // namespace
