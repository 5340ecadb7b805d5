// The planner on hand-made scenes (no GL).
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <gtest/gtest.h>

#include "assets/profile_file.hpp"
#include "assets/scene_file.hpp"

#include "lighting/light_math.hpp"
#include "lighting/planner.hpp"
#include "lighting/scene_frame.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"
#include "tools/corpus/scene_corpus.hpp"

namespace {

using namespace lucent::render;

Scene twoRooms() {
  // A floor, and a wall at z = 0 facing +z; one light in front of the wall,
  // one behind it (both above the floor).
  Scene s;
  s.materials.push_back(Material{});
  Surface floor, wall;
  floor.quad = {{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  wall.quad = {{-5, 0, 0}, {10, 0, 0}, {0, 4, 0}};
  s.surfaces = {floor, wall};
  Light front, behind;
  front.position = {0, 2, 2};
  behind.position = {0, 2, -2};
  front.attenuation = behind.attenuation = {0, 0, 1};
  s.lights = {front, behind};
  return s;
}

std::vector<int> lightsOf(const Plan& p, int surface) {
  std::vector<int> out;
  const SurfacePlan& sp = p.surfaces[surface];
  for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i)
    for (int k = 0; k < p.passes[i].count; ++k) out.push_back(p.lights[p.passes[i].first + k].light);
  std::sort(out.begin(), out.end());
  return out;
}

// The per-frame scene data follows the scene as it is at each update: an
// orbit moves a light with the frame, and a colour edited between frames
// changes its reach and brightest channel (lighting/scene_frame.hpp).
TEST(SceneFrame, FollowsOrbitsAndEditsAtEachUpdate) {
  Scene s = twoRooms();
  s.lights[1].orbit = {true, {0, 2, 0}, 3, {0, 1, 0}, 8};
  SceneFrame now(s);
  now.update(0);
  EXPECT_EQ(now.frame(), 0);
  EXPECT_EQ(now.position(0), s.lights[0].position);
  EXPECT_EQ(now.position(1), lightPositionAt(s.lights[1], 0));
  EXPECT_DOUBLE_EQ(now.cutoff(), negligibleFor(2));
  const double reach = now.reach(0);
  EXPECT_DOUBLE_EQ(reach, influenceRadius(s.lights[0], now.cutoff()));
  EXPECT_EQ(now.brightest(0), 1.0);
  s.lights[0].color = {0.5, 4, 2};
  now.update(2);
  EXPECT_EQ(now.position(1), lightPositionAt(s.lights[1], 2));
  EXPECT_NE(now.position(1), lightPositionAt(s.lights[1], 0));
  EXPECT_EQ(now.brightest(0), 4.0);
  EXPECT_DOUBLE_EQ(now.reach(0), 2 * reach) << "inverse-square: 4x the colour, 2x the reach";
  EXPECT_EQ(now.surfaceFrame(1).n, glm::dvec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(now.bounds(0).second, std::sqrt(50.0));
  // What it keeps from frame to frame (an orbit's plane, a light's reach)
  // follows edits too: the axis, the attenuation, and the colour back.
  s.lights[1].orbit.axis = {1, 0, 0};
  s.lights[0].attenuation = {0, 0, 4};
  s.lights[0].color = {1, 1, 1};
  now.update(3);
  EXPECT_EQ(now.position(1), lightPositionAt(s.lights[1], 3));
  EXPECT_DOUBLE_EQ(now.reach(0), influenceRadius(s.lights[0], now.cutoff()));
  EXPECT_DOUBLE_EQ(now.reach(0), reach / 2) << "4x the quadratic term, half the reach";
  // An orbit turned off stands at the light's position.
  s.lights[1].orbit.enabled = false;
  now.update(4);
  EXPECT_EQ(now.position(1), s.lights[1].position);
}

TEST(Planner, ALightBehindAWallGetsNoPassOnIt) {
  const Scene s = twoRooms();
  Planner planner(s, PlanDesc{});
  const Plan& p = planner.update(0);
  ASSERT_EQ(p.surfaces.size(), 2u);
  EXPECT_EQ(lightsOf(p, 0), (std::vector<int>{0, 1}));  // both light the floor
  EXPECT_EQ(lightsOf(p, 1), (std::vector<int>{0}));     // only the front one the wall
  EXPECT_EQ(p.surfaces[1].reaching, 1);
}

TEST(Planner, ColoursPastTheMediumpRangeAreDrawnPerPixel) {
  // The map shaders take c / D0 as a mediump uniform (kMaxMapColor): a
  // light brighter than that on a surface gets reference passes there, one
  // just within it a map.
  for (const double scale : {0.5, 2.0}) {
    Scene s = twoRooms();
    s.lights.resize(1);
    const double h = 2;  // the front light's height over the floor
    s.lights[0].color = glm::dvec3(scale * kMaxMapColor * h * h);
    PlanDesc d;
    d.method = Method::multi;
    Planner p(s, d);
    const Plan& plan = p.update(0);
    const SurfacePlan& floor = plan.surfaces[0];
    ASSERT_EQ(floor.pass_count, 1);
    EXPECT_EQ(plan.passes[floor.first_pass].kind, scale > 1 ? PassKind::pixel : PassKind::map) << scale;
  }
}

TEST(Planner, EstimatesAreWholeLevelsAndCountCutTails) {
  // Any difference may round a level apart: never below 1. Many dim lights
  // just past their reach from a wall add up: the estimate grows with them.
  Scene s = twoRooms();
  s.lights.resize(1);
  PlanDesc d;
  d.method = Method::multi;
  Planner one(s, d);
  EXPECT_GE(one.update(0).surfaces[0].estimated_error, 1.0);
  EXPECT_EQ(one.update(0).surfaces[0].estimated_error, std::floor(one.update(0).surfaces[0].estimated_error));
  Scene many = twoRooms();
  many.lights.clear();
  for (int i = 0; i < 400; ++i) {
    Light l;
    l.position = {-5 + 0.025 * i, 2, 3.5};  // in front of the wall, far from its reach
    l.attenuation = {0, 0, 1};
    l.color = glm::dvec3(0.02);
    many.lights.push_back(l);
  }
  Planner p(many, d);
  const Plan& plan = p.update(0);
  EXPECT_GT(plan.surfaces[1].estimated_error, one.update(0).surfaces[1].estimated_error);
}

TEST(Planner, EstimatesCountTheLatticeLeftOverOverTheUsesOwnExtent) {
  // Near the constant corner (as corpus seed 1000533): a small kq decides
  // the tail only far out, and over a 120 m floor 2.9 below the light the
  // map is read out to u ~ 29, where the lattice's constant map is far from
  // it; the table of left-overs the planner kept then (taken to u = 10)
  // said 1 level. It now counts each light's own left-over alone.
  Scene s = lucent::test::manyLightFloor(0);
  s.surfaces[0].quad = {{-60, 0, 60}, {120, 0, 0}, {0, 0, -120}};
  Light l;
  l.position = {0, 2.9, 0};
  l.attenuation = {0.1188, 0, 1e-5};
  l.color = glm::dvec3(0.07);  // within kMapPixelLevels (2): drawn from its map
  s.lights = {l};
  PlanDesc d;
  d.method = Method::multi;
  Planner p(s, d);
  const Plan& plan = p.update(0);
  // The left-over of the nearest lattice map over that extent, in levels.
  const Mix mix = mixFor(l.attenuation, 2.9);
  const LightOnSurface placed = placeLight(s.surfaces[0], surfaceFrame(s.surfaces[0].quad), l, l.position,
                                           negligibleFor(1));
  const LatticeFit fit = fitLattice(mix, latticeMix(nearestLatticePoint(mix, 16), 16), placed.needed_u);
  const double levels = 255.0 * maxChannel(placed.brightness) * fit.error;
  ASSERT_EQ(plan.surfaces[0].pass_count, 1);
  ASSERT_EQ(plan.passes[plan.surfaces[0].first_pass].kind, PassKind::map);
  EXPECT_GT(placed.needed_u, 10);  // past that table's u <= 10
  EXPECT_GT(levels, 1);
  EXPECT_GE(plan.surfaces[0].estimated_error, levels);
}

// Corpus seed 6022's wall (x = -3.35, facing +x) and three of its lights:
// a dim one 7.6 away (mix 98% constant), a bright one 0.06 from it and a
// sharp spot whose footprint is a tenth of the wall.
Scene seed6022Wall() {
  const char* text = R"({"version": 1,
    "camera": {"position": [0.8966715, 1.21293, 1.241963], "target": [-0.9172772, 1.965015, 1.689263],
               "fov_y_deg": 47.81995, "near": 0.03085498, "far": 30.85498},
    "ambient": [0.00018869, 0.0002197824, 0.0001684687],
    "materials": {"m0": {"base_color": [0.3911409, 0.6805636, 0.6045621]}},
    "lights": [
      {"type": "point", "color": [0.2608633, 0.2608633, 0.2608633], "attenuation": [0.1784481, 0, 6.418949e-05],
       "position": [4.230982, 2.064513, 2.206026], "static": true},
      {"type": "point", "color": [26.46836, 18.20696, 39.395], "attenuation": [0.2220562, 0, 0],
       "position": [-3.293805, 0.06034704, 1.675672], "static": true},
      {"type": "spot", "color": [0.1916521, 0.3622121, 0.2256853], "attenuation": [0.09846027, 6.577718, 102.049],
       "position": [-3.325342, 1.385458, -1.56171], "direction": [-0.8157629, -0.1595762, 0.5559374],
       "cutoff_deg": 90, "exponent": 10.38355}],
    "surfaces": [{"material": "m0", "quad": {"origin": [-3.353377, 0, -2.174287], "u": [0, 2.108754, 0],
                                             "v": [0, 0, 4.348573]}}]})";
  auto scene = lucent::assets::parseScene(text, "seed6022Wall");
  EXPECT_TRUE(scene.ok());
  return scene.value();
}

TEST(Planner, EstimatesCountAMapLightsLeftOverOverTheExtentItLights) {
  // The dim light's own left-over over the wall (u < 0.6 at 7.6 away) is a
  // fraction of a level; a table taken over u to 10 at the nearest of a
  // 64 x 64 grid of mixes counted 11 and sent the wall per pixel.
  const Scene s = seed6022Wall();
  PlanDesc d;
  d.method = Method::multi;
  Planner p(s, d);
  const Plan& plan = p.update(0);
  const Light& dim = s.lights[0];
  const double h = dim.position.x - s.surfaces[0].quad.origin.x;
  const Mix mix = mixFor(dim.attenuation, h);
  const Mix grid{63 / 64.0, 0, 1 / 64.0};  // the table's cell for this mix
  const LatticeFit over10 = fitLattice(grid, latticeMix(nearestLatticePoint(grid, 16), 16), 10);
  const double peak = maxChannel(dim.color) / attenuationAt(dim.attenuation, h);
  const double albedo = maxChannel(s.materials[0].base_color);
  ASSERT_NEAR(mix.wc, grid.wc, 0.5 / 64);
  ASSERT_GT(255 * albedo * peak * over10.error, 5);  // what the table said
  EXPECT_LE(plan.surfaces[0].estimated_error, 2);
}

TEST(Planner, PassesArePricedOverTheirOwnLightsFootprints) {
  // The spot is drawn per pixel, clipped to its footprint (a tenth of the
  // wall); the other two are map lights over all of it. Priced over the
  // mean footprint of all three (0.69 of the wall) its pass cost more than
  // a per-pixel pass of all three; over its own, auto keeps the maps.
  // (The part of the wall in view is white: drawn so, no light is drawn.)
  const Scene s = seed6022Wall();
  PlanDesc d;
  d.white = false;
  Planner p(s, d);
  const Plan& plan = p.update(0);
  const SurfacePlan& sp = plan.surfaces[0];
  std::map<PassKind, std::vector<int>> by_kind;
  for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i)
    for (int k = 0; k < plan.passes[i].count; ++k)
      by_kind[plan.passes[i].kind].push_back(plan.lights[plan.passes[i].first + k].light);
  EXPECT_EQ(by_kind[PassKind::pixel], std::vector<int>{2});
  EXPECT_EQ(by_kind[PassKind::map].size(), 2u);
  for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
    if (plan.passes[i].kind != PassKind::pixel) continue;
    EXPECT_LT((plan.passes[i].hi.x - plan.passes[i].lo.x) * (plan.passes[i].hi.y - plan.passes[i].lo.y), 0.2);
  }
}

// Six small lights far apart over a 10 x 10 floor, and six together at
// its centre.
Scene sixLightsFloor(bool apart) {
  Scene s;
  s.camera.position = {0, 12, 9};
  s.camera.target = {0, 0, 0};
  s.ambient = glm::dvec3(0.05);
  s.materials.push_back(Material{});
  Surface floor;
  floor.quad = {{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  s.surfaces.push_back(floor);
  for (int i = 0; i < 6; ++i) {
    Light l;
    l.position = apart ? glm::dvec3(-4 + 3.2 * (i % 3) + 0.4 * (i / 3), 0.3, -3 + 6 * (i / 3)) : glm::dvec3(0.01 * i, 0.3, 0);
    l.color = glm::dvec3(0.05);
    l.attenuation = {1, 0, 40};
    s.lights.push_back(l);
  }
  return s;
}

TEST(Planner, AutoSplitsAPassWhereItsLightsLieApart) {
  // Apart, each light's pass covers its own footprint and fetches one map
  // a fragment: cheaper than one pass of six over their union box. Together
  // the six share one pass. multi packs kMaxMultiLights a pass either way.
  const auto passCounts = [](const Plan& plan) {
    std::vector<int> counts;
    const SurfacePlan& sp = plan.surfaces[0];
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) counts.push_back(plan.passes[i].count);
    return counts;
  };
  const Scene apart = sixLightsFloor(true), together = sixLightsFloor(false);
  Planner split(apart, PlanDesc{});
  EXPECT_EQ(passCounts(split.update(0)), std::vector<int>(6, 1));
  EXPECT_LE(split.plan().surfaces[0].estimated_error, 3);
  PlanDesc m;
  m.method = Method::multi;
  Planner packed(apart, m);
  EXPECT_EQ(passCounts(packed.update(0)), std::vector<int>{6});
  Planner shared(together, PlanDesc{});
  EXPECT_EQ(passCounts(shared.update(0)), std::vector<int>{6});
  // Within the budget: three passes at most.
  PlanDesc three;
  three.budget = 3;
  Planner tight(apart, three);
  const std::vector<int> counts = passCounts(tight.update(0));
  EXPECT_EQ(counts.size(), 3u);
  EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), 0), 6);
  // A pass costs so much that no split pays: one pass.
  PlanDesc dear;
  dear.costs.pass_us = 1e6;
  Planner costly(apart, dear);
  EXPECT_EQ(passCounts(costly.update(0)), std::vector<int>{6});
}

TEST(Planner, NoLightNoPassAndUnreachedLightsCostNothing) {
  Scene s = twoRooms();
  s.lights.clear();
  Planner empty(s, PlanDesc{});
  EXPECT_EQ(empty.update(0).totals.passes, 0);
  Light far;
  far.position = {0, 500, 0};
  far.attenuation = {0, 0, 1};
  far.color = {0.01, 0.01, 0.01};
  s.lights = {far};
  Planner planner(s, PlanDesc{});
  const Plan& p = planner.update(0);
  EXPECT_EQ(p.totals.passes, 0);
  EXPECT_EQ(p.totals.lights_planned, 0);
  // Past its reach it is below the cut-off (half a level) everywhere, which
  // the bound carries.
  EXPECT_GT(p.surfaces[0].error_bound, 0);
  EXPECT_LE(p.surfaces[0].error_bound, 0.5);
}

TEST(Planner, TheBudgetIsRespectedAndWhatItDropsIsBounded) {
  const Scene s = lucent::test::manyLightFloor(200);
  for (int budget : {1, 2, 4, 8}) {
    PlanDesc d;
    d.method = Method::multi;
    d.budget = budget;
    d.tiles = false;  // the surface's one budget (tiles: tile_test.cpp)
    Planner planner(s, d);
    const Plan& p = planner.update(0);
    EXPECT_LE(p.surfaces[0].pass_count, budget);
    EXPECT_EQ(p.totals.lights_planned, std::min(200, budget * kMaxMultiLights));
    EXPECT_GT(p.surfaces[0].faded_count, 200 - budget * kMaxMultiLights - 1);
    // The bound covers at least every light left out entirely.
    double dropped = 0;
    for (int i = 0; i < p.surfaces[0].faded_count; ++i) {
      const int l = p.faded[p.surfaces[0].first_faded + i];
      if (std::find_if(p.lights.begin(), p.lights.end(), [&](const PlannedLight& x) { return x.light == l; }) ==
          p.lights.end())
        dropped += 255 * peakOnQuad(s.lights[l], s.lights[l].position, s.surfaces[0].quad,
                                    surfaceFrame(s.surfaces[0].quad));
    }
    EXPECT_GE(p.surfaces[0].error_bound, dropped) << budget;
  }
  PlanDesc d;
  d.budget = 2;
  d.lights_per_pass = 3;
  d.tiles = false;
  Planner k3(s, d);
  for (int i = 0; i < k3.update(0).surfaces[0].pass_count; ++i) EXPECT_LE(k3.plan().passes[i].count, 3);
}

TEST(Planner, OrderIsStableUnderSmallMoves) {
  Scene s = lucent::test::manyLightFloor(60);
  PlanDesc d;
  d.method = Method::multi;
  d.budget = 4;
  Planner a(s, d);
  const Plan pa = a.update(0);
  for (Light& l : s.lights) l.position += glm::dvec3(1e-4, 0, -1e-4);
  Planner b(s, d);
  const Plan& pb = b.update(0);
  EXPECT_EQ(lightsOf(pa, 0), lightsOf(pb, 0));
  std::vector<int> fa(pa.faded), fb(pb.faded);
  std::sort(fa.begin(), fa.end());
  std::sort(fb.begin(), fb.end());
  EXPECT_EQ(fa, fb);
}

TEST(Planner, FadingIsContinuousAcrossFrames) {
  // 30 lights, budget for 14: one light sweeps towards the floor and back,
  // so it crosses the cut in rank both ways.
  Scene s = lucent::test::manyLightFloor(30);
  Light& mover = s.lights[0];
  mover.orbit.enabled = true;
  mover.orbit.center = {0, 3, 0};
  mover.orbit.axis = {1, 0, 0};
  mover.orbit.radius = 2.8;
  mover.orbit.period_frames = 400;
  PlanDesc d;
  d.method = Method::multi;
  d.budget = 2;
  d.tiles = false;  // one weight per light (a tiled surface has one a tile)
  Planner planner(s, d);
  std::map<int, float> last;
  float biggest_step = 0;
  bool entered = false, left = false;
  for (int f = 0; f <= 400; ++f) {
    const Plan& p = planner.update(f);
    std::map<int, float> now;
    for (const PlannedLight& l : p.lights) now[l.light] = l.weight;
    if (f > 0) {
      for (int l = 0; l < 30; ++l) {
        const float a = last.count(l) ? last[l] : 0.f, b = now.count(l) ? now[l] : 0.f;
        biggest_step = std::max(biggest_step, std::abs(a - b));
      }
      entered = entered || (!last.count(0) && now.count(0));
      left = left || (last.count(0) && !now.count(0));
    }
    last = now;
  }
  EXPECT_TRUE(entered && left) << "the mover should cross the budget";
  EXPECT_LT(biggest_step, 0.2f) << "a weight jumped between two frames";
}

TEST(Planner, MergedTexturesStayWithinTheirBudget) {
  Scene s = twoRooms();
  for (Light& l : s.lights) l.is_static = true;
  PlanDesc d;  // auto: static lights merge
  Planner all(s, d);
  EXPECT_EQ(all.update(0).totals.merged_surfaces, 2);
  EXPECT_LE(all.plan().totals.merged_bytes, kDefaultMergeBudgetBytes);
  d.merge_budget_bytes = all.plan().totals.merged_bytes - 1;  // one no longer fits
  Planner tight(s, d);
  const Plan& p = tight.update(0);
  EXPECT_EQ(p.totals.merged_surfaces, 1);
  EXPECT_LE(p.totals.merged_bytes, d.merge_budget_bytes);
  int multi = 0;
  for (const SurfacePlan& sp : p.surfaces) multi += sp.kind == PassKind::map;
  EXPECT_EQ(multi, 1);
}

TEST(Planner, FootprintRectanglesHoldTheInfluenceDisc) {
  const Scene s = lucent::test::manyLightFloor(20);
  Planner planner(s, PlanDesc{});
  const Plan& p = planner.update(0);
  for (int i = 0; i < p.surfaces[0].pass_count; ++i) {
    const PlannedPass& pass = p.passes[i];
    EXPECT_TRUE(pass.clipped());
    const glm::dvec2 extent = pass.hi - pass.lo;
    EXPECT_LT(extent.x * extent.y, 1.0);
  }
  glm::dvec2 lo, hi;
  EXPECT_TRUE(footprintRect(s.surfaces[0].quad, {0, 0, 0}, 4, lo, hi));
  EXPECT_NEAR(lo.x, 0.4, 1e-12);
  EXPECT_NEAR(hi.x, 0.6, 1e-12);
  EXPECT_FALSE(footprintRect(s.surfaces[0].quad, {100, 0, 0}, 4, lo, hi));
}

}  // namespace

namespace {
// Lights in surface 0's merge at `frame` (0: not merged).
int mergedLights(Planner& p, int frame) {
  const Plan& plan = p.update(frame);
  const SurfacePlan& sp = plan.surfaces[0];
  return sp.kind == PassKind::merged ? plan.passes[sp.first_pass].count : 0;
}
// Whether `light` is in surface 0's merge in the last plan.
bool inMerge(const Planner& p, int light) {
  const Plan& plan = p.plan();
  const SurfacePlan& sp = plan.surfaces[0];
  if (sp.kind != PassKind::merged) return false;
  const PlannedPass& merge = plan.passes[sp.first_pass];
  for (int k = merge.first; k < merge.first + merge.count; ++k)
    if (plan.lights[k].light == light) return true;
  return false;
}
}  // namespace

TEST(Planner, LightsThatStopMovingMergeAndLeaveTheMergeWhenMovedOrEdited) {
  // auto merges static lights; a light not flagged static merges once it
  // has stood still for kStillFrames frames, and leaves the merge the frame
  // it moves or is edited. (A merge redone each frame is priced so high
  // here that moving lights never merge: that choice has its own test,
  // AMovingLightMergesWhereRedoingTheMergeCostsLessThanItsPasses.)
  Scene s = twoRooms();  // both lights over the floor, neither static
  PlanDesc d;
  d.costs.merge_texel_ns = 1e9;
  Planner p(s, d);
  for (int f = 0; f < kStillFrames; ++f) EXPECT_EQ(mergedLights(p, f), 0) << f;
  int f = kStillFrames;
  EXPECT_EQ(mergedLights(p, f), 2);
  // Once one moves, the other may stay merged or not (auto prices a merge
  // beside one light's pass against both in one pass: choose); the one
  // that moved is not merged until it has stood still again.
  s.lights[0].position += glm::dvec3(0.1, 0, 0);  // the app moves one
  for (const int end = ++f + kStillFrames; f < end; ++f) {
    (void)p.update(f);
    EXPECT_FALSE(inMerge(p, 0)) << f;
  }
  EXPECT_EQ(mergedLights(p, f), 2);
  s.lights[1].color *= 0.5;  // edited in place
  for (const int end = ++f + kStillFrames; f < end; ++f) {
    (void)p.update(f);
    EXPECT_FALSE(inMerge(p, 1)) << f;
  }
  EXPECT_EQ(mergedLights(p, f), 2);
  // An orbiting light never stops.
  s.lights[0].orbit.enabled = true;
  s.lights[0].orbit.center = s.lights[0].position;
  s.lights[0].orbit.radius = 0.5;
  for (const int end = ++f + 3 * kStillFrames; f < end; ++f) {
    (void)p.update(f);
    EXPECT_FALSE(inMerge(p, 0)) << f;
  }
}

TEST(Planner, AMovingLightMergesWhereRedoingTheMergeCostsLessThanItsPasses) {
  // tests/scenes/lm_long_tail.json: one orbiting light whose long tail no
  // map holds, over an 8 x 8 floor. Its per-pixel pass over the floor
  // costs more than a merge redone each frame (about 130 x 130 texels, one
  // light: merge_texel_ns each) and the merge's draw, so auto merges it,
  // every frame; where redoing a merge is priced high, it goes per pixel.
  const Scene s = lucent::assets::loadScene(lucent::test::sourcePath("tests/scenes/lm_long_tail.json")).value();
  for (const double merge_texel_ns : {CostProfile{}.merge_texel_ns, 1e3}) {
    PlanDesc d;
    d.costs.merge_texel_ns = merge_texel_ns;
    Planner p(s, d);
    for (int frame : {0, 1, 40}) {
      const Plan& plan = p.update(frame);
      const SurfacePlan& sp = plan.surfaces[0];
      if (merge_texel_ns < 100) {
        ASSERT_EQ(sp.kind, PassKind::merged) << frame;
        EXPECT_EQ(sp.pass_count, 1) << frame;
        EXPECT_EQ(plan.passes[sp.first_pass].count, 1) << frame;
        EXPECT_GE(sp.merged_width, 66) << "sized by the moving light's height";
      } else {
        EXPECT_EQ(sp.kind, PassKind::pixel) << frame;
      }
      EXPECT_LE(sp.estimated_error, 3.0) << frame;
    }
  }
}

TEST(Planner, ALightTheMapsCannotDrawTakesARadialTableWhereThatCostsLess) {
  // docs/planner.md, "Tables on a plane": lm_long_tail's light, which no
  // map holds, is merged every frame on llvmpipe's profile (its cheapest
  // there); softpipe's prices a fragment so dear next to its tables that,
  // at 320 x 192, one radial table pass over the floor costs about half
  // the merge's redo and draw, so auto draws the floor as the radial
  // method does, its table spanning the light's extent.
  const Scene s = lucent::assets::loadScene(lucent::test::sourcePath("tests/scenes/lm_long_tail.json")).value();
  auto softpipe = lucent::assets::loadProfile(lucent::test::sourcePath("docs/profiles/softpipe.json"));
  ASSERT_TRUE(softpipe.ok()) << softpipe.error().message;
  const auto planned = [&](const CostProfile& costs, int frame) {
    PlanDesc d;
    d.costs = costs;
    d.width = 320, d.height = 192;
    d.volumes = true;  // a plane takes tables, not volumes, whose estimate missed one (seed 49)
    Planner p(s, d);
    Plan plan;
    for (int f = 0; f <= frame; ++f) plan = p.update(f);
    return plan;
  };
  for (int frame : {0, 40}) {
    const Plan sp = planned(*softpipe, frame);
    const SurfacePlan& floor = sp.surfaces[0];
    ASSERT_EQ(floor.kind, PassKind::radial) << frame;
    ASSERT_EQ(floor.pass_count, 1) << frame;
    EXPECT_EQ(sp.passes[floor.first_pass].count, 1) << frame;
    EXPECT_GT(sp.light_extent[0], 0.0) << "the table spans the light's extent";
    EXPECT_LE(floor.estimated_error, 3.0) << frame;
    const Plan lp = planned(CostProfile{}, frame);
    EXPECT_EQ(lp.surfaces[0].kind, PassKind::merged) << frame;
    EXPECT_EQ(lp.light_extent[0], 0.0) << "no table reads it";
  }
  // Tables only beside a light the maps cannot draw: with free tables, a
  // light they can draw keeps its maps (a pass, or its merge redone).
  Scene near = s;
  near.lights[0].attenuation = {1, 0, 1};
  PlanDesc free;
  free.costs = lucent::test::freeTables();
  Planner p(near, free);
  EXPECT_NE(p.update(0).surfaces[0].kind, PassKind::radial);
  // Nor beside a spot per pixel for its cookie (exponent 128: the cookie
  // misses its lobe), which a table's pass would draw with that cookie.
  Scene spotted = s;
  Light spot;
  spot.type = LightType::spot;
  spot.position = {0, 2, 0};
  spot.direction = {0, -1, 0};
  spot.cutoff_deg = 48;
  spot.exponent = 128;
  spot.color = {20, 20, 20};
  spotted.lights.push_back(spot);
  PlanDesc sd;
  sd.costs = *softpipe;
  sd.width = 320, sd.height = 192;
  Planner with_spot(spotted, sd);
  const Plan& wp = with_spot.update(0);
  const SurfacePlan& wf = wp.surfaces[0];
  bool spot_per_pixel = false;
  for (int k = wf.first_pass; k < wf.first_pass + wf.pass_count; ++k)
    for (int i = 0; i < wp.passes[k].count; ++i)
      spot_per_pixel = spot_per_pixel || (wp.passes[k].kind == PassKind::pixel && wp.lights[wp.passes[k].first + i].light == 1);
  EXPECT_TRUE(spot_per_pixel) << "the spot is per pixel for its cookie";
  EXPECT_NE(wf.kind, PassKind::radial);
}

TEST(Planner, APlaneTakesRadialTablesNotVolumes) {
  // The corpus' seed 49 on softpipe's profile, volumes at hand: a wall
  // that takes tables (docs/planner.md, "Tables on a plane") drew from a
  // volume 10 levels off where its estimate said 1 (its table measured 1),
  // so a plane under auto takes radial tables only.
  lucent::corpus::CorpusDesc cd;
  cd.root = LUCENT_SOURCE_DIR;
  auto parsed = lucent::assets::parseScene(lucent::corpus::generateScene(49, cd), "seed-49.json");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  const Scene s = *parsed;
  auto softpipe = lucent::assets::loadProfile(lucent::test::sourcePath("docs/profiles/softpipe.json"));
  ASSERT_TRUE(softpipe.ok()) << softpipe.error().message;
  PlanDesc d;
  d.costs = *softpipe;
  d.width = 320, d.height = 192;
  d.volumes = true;
  Planner p(s, d);
  const Plan& plan = p.update(0);
  int tables = 0;
  for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
    if (!s.surfaces[i].planar) continue;
    const SurfacePlan& sp = plan.surfaces[i];
    for (int k = sp.first_pass; k < sp.first_pass + sp.pass_count; ++k) {
      EXPECT_NE(plan.passes[k].kind, PassKind::volume) << "surface " << i;
      tables += plan.passes[k].kind == PassKind::radial;
    }
  }
  EXPECT_GT(tables, 0) << "some plane takes tables";
}

TEST(Planner, ACurvedPieceGoesPerPixelWhereThatCostsLessThanItsTables) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;

  // tests/scenes/duck_points.json: three point lights over the duck's
  // curved piece. auto draws them from radial tables, or all per pixel
  // where the profile prices a table light over a per-pixel one
  // (docs/planner.md, "Curved pieces"): so on llvmpipe's profile, and not
  // on softpipe's, whose tables are cheap next to its per-pixel lights.
  const Scene s = lucent::assets::loadScene(lucent::test::sourcePath("tests/scenes/duck_points.json")).value();
  const auto curvedPasses = [&](const CostProfile& costs) {
    PlanDesc d;
    d.costs = costs;
    Planner p(s, d);
    const Plan& plan = p.update(0);
    std::map<PassKind, int> lights;
    for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
      if (s.surfaces[i].planar) continue;
      const SurfacePlan& sp = plan.surfaces[i];
      EXPECT_LE(sp.estimated_error, 3.0);
      for (int k = sp.first_pass; k < sp.first_pass + sp.pass_count; ++k) lights[plan.passes[k].kind] += plan.passes[k].count;
    }
    return lights;
  };
  CostProfile dear_tables, cheap_tables;
  dear_tables.radial_light_ns = 100;
  cheap_tables.radial_light_ns = cheap_tables.radial_fragment_ns = 0;
  EXPECT_EQ(curvedPasses(dear_tables), (std::map<PassKind, int>{{PassKind::pixel, 3}}));
  EXPECT_EQ(curvedPasses(cheap_tables), (std::map<PassKind, int>{{PassKind::radial, 3}}));
  EXPECT_EQ(curvedPasses(CostProfile{}), (std::map<PassKind, int>{{PassKind::pixel, 3}})) << "llvmpipe's";
  auto softpipe = lucent::assets::loadProfile(lucent::test::sourcePath("docs/profiles/softpipe.json"));
  ASSERT_TRUE(softpipe.ok()) << softpipe.error().message;
  EXPECT_EQ(curvedPasses(*softpipe), (std::map<PassKind, int>{{PassKind::radial, 3}}));
}

TEST(Planner, ALightNearThePlaneSplitsBetweenTheMergeAndAClippedPixelPass) {
  // docs/planner.md, "Near lights": a static light 0.05 over the floor is
  // too sharp at its foot for the merge's texels. Its far field goes into
  // the merge (window W > 0), its near field per pixel (window -W), clipped
  // to the disc of radius W; the floor stays merged.
  Scene s = twoRooms();
  s.surfaces.resize(1);
  for (Light& l : s.lights) l.is_static = true;
  Light low;
  low.position = {1, 0.05, 1};
  low.attenuation = {1, 0, 0.5};
  low.is_static = true;
  s.lights.push_back(low);
  for (Method m : {Method::automatic, Method::merged}) {
    PlanDesc d;
    d.method = m;
    Planner planner(s, d);
    const Plan& p = planner.update(0);
    const SurfacePlan& sp = p.surfaces[0];
    ASSERT_EQ(sp.kind, PassKind::merged) << methodName(m);
    float far = 0, near = 0;
    const PlannedPass* near_pass = nullptr;
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i)
      for (int k = 0; k < p.passes[i].count; ++k) {
        const PlannedLight& l = p.lights[p.passes[i].first + k];
        if (l.light != 2) {
          EXPECT_EQ(l.window, 0.f);
          continue;
        }
        if (p.passes[i].kind == PassKind::merged) far = l.window;
        if (p.passes[i].kind == PassKind::pixel) near = l.window, near_pass = &p.passes[i];
      }
    EXPECT_GE(far, 4 * 0.05f) << methodName(m);
    EXPECT_EQ(near, -far) << methodName(m);
    ASSERT_NE(near_pass, nullptr) << methodName(m);
    // Clipped to the window's disc: W over the 10 m floor each way.
    const glm::dvec2 extent = near_pass->hi - near_pass->lo;
    EXPECT_LE(extent.x, 2 * far / 10.0 + 1e-6);
    EXPECT_LE(extent.y, 2 * far / 10.0 + 1e-6);
    EXPECT_LE(sp.estimated_error, 3.0) << methodName(m);  // auto's default target
  }
  // Not flagged static under auto (and not still yet): no merge, no split.
  s.lights[2].is_static = false;
  Planner moving(s, PlanDesc{});
  const Plan& p = moving.update(0);
  for (const PlannedLight& l : p.lights) EXPECT_EQ(l.window, 0.f);
}

TEST(Planner, AnEightBitMergeOfETakesNoLightPastItsHeadroom) {
  // docs/planner.md, "Merges in 8 bits": a textured floor whose uv scale is
  // not whole merges E, not albedo x E; in 8 bits E is held over a headroom
  // of 2, so a light that lights this dark floor to E ~ 3 (albedo x E 0.7,
  // not saturated) is drawn in passes (merged, such a light drew a
  // GLES2-minimum device's wall 149 levels dark: seed 1000102), while a dim
  // one still merges. In half floats both merge.
  Scene s = twoRooms();
  s.surfaces.resize(1);
  auto texture = std::make_shared<Image>(4, 4);
  std::fill(texture->rgba.begin(), texture->rgba.end(), std::uint8_t(200));
  s.materials[0].texture = texture;
  s.materials[0].base_color = glm::dvec3(0.3);
  s.surfaces[0].uv_scale = {0.55, 0.55};
  s.lights.resize(2);
  s.lights[0].position = {0, 3, 0};
  s.lights[0].color = glm::dvec3(3);
  s.lights[0].attenuation = {1, 0, 0};
  s.lights[1].position = {2, 3, 2};
  s.lights[1].color = glm::dvec3(0.3);
  s.lights[1].attenuation = {1, 0, 0.5};
  for (Light& l : s.lights) l.is_static = true;
  const auto mergedLights = [](const Plan& p) {
    std::vector<int> out;
    const SurfacePlan& sp = p.surfaces[0];
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i)
      if (p.passes[i].kind == PassKind::merged)
        for (int k = 0; k < p.passes[i].count; ++k) out.push_back(p.lights[p.passes[i].first + k].light);
    return out;
  };
  for (Method m : {Method::merged, Method::automatic}) {
    PlanDesc eight;
    eight.method = m;
    eight.merged_texel_bytes = 4;
    Planner p8(s, eight);
    const Plan& plan8 = p8.update(0);
    ASSERT_FALSE(plan8.surfaces[0].merged_albedo) << methodName(m);
    EXPECT_EQ(mergedLights(plan8), std::vector<int>{1}) << methodName(m);
    EXPECT_EQ(lightsOf(plan8, 0), (std::vector<int>{0, 1})) << methodName(m);  // the bright one in a pass
    EXPECT_LE(plan8.surfaces[0].merged_peak, kMergedHeadroom8) << methodName(m);
    PlanDesc half = eight;
    half.merged_texel_bytes = 8;
    Planner p16(s, half);
    EXPECT_EQ(mergedLights(p16.update(0)), (std::vector<int>{0, 1})) << methodName(m);
  }
}

TEST(Planner, AloneANearStaticLightTakesItsOwnPassNotAMergeAndAPass) {
  // auto splits a near light between the merge and a pixel pass only beside
  // a merge it draws anyway: alone, the merge's draw and the near field's
  // pass would both be drawn where one pass does (the corpus' seed 5010).
  Scene s = twoRooms();
  s.surfaces.resize(1);
  s.lights.clear();
  Light low;
  low.position = {1, 0.05, 1};
  low.attenuation = {1, 0, 0.5};
  low.is_static = true;
  s.lights.push_back(low);
  Planner planner(s, PlanDesc{});
  const Plan& p = planner.update(0);
  const SurfacePlan& sp = p.surfaces[0];
  EXPECT_NE(sp.kind, PassKind::merged);
  EXPECT_EQ(sp.pass_count, 1);
  for (const PlannedLight& l : p.lights) EXPECT_EQ(l.window, 0.f);
}

TEST(Planner, SurfacesOutOfViewTakeNoLights) {
  // docs/planner.md, "Surfaces out of view": a room seen from inside,
  // looking at its front wall. The wall behind the eye and a panel far to
  // the left are lit by the same lights, but no pixel shows them: they are
  // planned with none, and only the surfaces in view cost the planner.
  Scene s;
  s.camera.position = {0, 2, 0};
  s.camera.target = {0, 2, -5};
  s.materials.push_back(Material{});
  Surface floor, front, back, panel;
  floor.quad = {{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  front.quad = {{-5, 0, -5}, {10, 0, 0}, {0, 4, 0}};
  back.quad = {{5, 0, 5}, {-10, 0, 0}, {0, 4, 0}};
  panel.quad = {{-60, 0, -4}, {0, 4, 0}, {0, 0, 8}};  // facing +x, left of the view
  s.surfaces = {floor, front, back, panel};
  for (const glm::dvec3 p : {glm::dvec3(0, 3, -3), glm::dvec3(0, 3, 3), glm::dvec3(-55, 2, 0)}) {
    Light l;
    l.position = p;
    l.color = glm::dvec3(0.5);
    l.attenuation = {0, 0, 0.02};  // reaching every surface
    s.lights.push_back(l);
  }
  for (const Method m : {Method::automatic, Method::multi, Method::merged}) {
    PlanDesc d;
    d.method = m;
    Planner planner(s, d);
    const Plan& p = planner.update(0);
    EXPECT_GT(p.surfaces[0].reaching, 0) << methodName(m);
    EXPECT_GT(p.surfaces[1].reaching, 0) << methodName(m);
    for (const int hidden : {2, 3}) {
      EXPECT_EQ(p.surfaces[hidden].reaching, 0) << methodName(m) << " " << hidden;
      EXPECT_EQ(p.surfaces[hidden].pass_count, 0) << methodName(m) << " " << hidden;
      EXPECT_EQ(p.surfaces[hidden].faded_count, 0) << methodName(m) << " " << hidden;
      EXPECT_NE(p.surfaces[hidden].kind, PassKind::merged) << methodName(m) << " " << hidden;
      // Nor a share of the merge budget (the wall behind the eye was sized
      // as one crossing the camera plane: 1026 texels a side).
      EXPECT_EQ(p.surfaces[hidden].merged_width, 0) << methodName(m) << " " << hidden;
      // Turned to face it, the same lights reach it and are drawn.
      Scene turned = s;
      turned.camera.target = hidden == 2 ? glm::dvec3(0, 2, 5) : glm::dvec3(-60, 2, 0);
      Planner other(turned, d);
      const Plan& q = other.update(0);
      EXPECT_GT(q.surfaces[hidden].reaching, 0) << methodName(m) << " " << hidden;
      EXPECT_GT(q.surfaces[hidden].pass_count, 0) << methodName(m) << " " << hidden;
      EXPECT_EQ(q.surfaces[1].reaching, 0) << methodName(m) << " " << hidden;  // now behind the eye
    }
  }
}

TEST(Planner, PastSaturationTheEstimateIsTheFlipLevelAlone) {
  // The kept light takes the whole floor past 1.5 (clamp(albedo x E) = 1
  // everywhere): what its map misses (0.9 of a level at its peak of 50,
  // and half a level of rounding, 2 whole levels) cannot show while it
  // stays within the margin.
  Scene s = lucent::test::saturatedFloor(50);
  s.lights[0].attenuation = {1, 0.15, 0};
  PlanDesc d;
  d.method = Method::multi;
  Planner planner(s, d);
  const Plan& p = planner.update(0);
  ASSERT_EQ(p.surfaces[0].saturated, 20);
  ASSERT_EQ(p.passes[p.surfaces[0].first_pass].kind, PassKind::map);
  const Mix mix = mixFor(s.lights[0].attenuation, 3);
  const LightOnSurface placed = placeLight(s.surfaces[0], surfaceFrame(s.surfaces[0].quad), s.lights[0],
                                           s.lights[0].position, negligibleFor(1));
  const LatticeFit fit = fitLattice(mix, latticeMix(nearestLatticePoint(mix, 16), 16), placed.needed_u);
  ASSERT_GT(255 * 0.8 * maxChannel(placed.brightness) * fit.error, 0.5);  // unsaturated: 2 levels or more
  EXPECT_EQ(p.surfaces[0].estimated_error, 1);
}

TEST(Planner, ASurfaceSaturatedInPartsKeepsEachPartsLights) {
  // docs/planner.md, "Saturated surfaces": each light saturates its own
  // half of the floor, neither the whole. In quarters of the quad each
  // quarter's own light takes it past the margin, so the two are kept and
  // the 20 faint lights dropped. (auto draws that floor white: counted
  // exact, the two take even their far corners past 1. Not here.)
  for (const Method m : {Method::automatic, Method::multi}) {
    PlanDesc d;
    d.method = m;
    d.white = false;
    const Scene s = lucent::test::saturatedHalves(600);
    Planner planner(s, d);
    const Plan& p = planner.update(0);
    EXPECT_EQ(p.surfaces[0].reaching, 22) << methodName(m);
    EXPECT_EQ(p.surfaces[0].saturated, 20) << methodName(m);
    EXPECT_EQ(p.surfaces[0].faded_count, 0) << methodName(m);
    EXPECT_EQ(lightsOf(p, 0), (std::vector<int>{0, 1})) << methodName(m);
    EXPECT_EQ(p.surfaces[0].estimated_error, 1) << methodName(m);
  }
  // One of them alone leaves the other half short: every light is drawn.
  {
    Scene s = lucent::test::saturatedHalves(600);
    s.lights.erase(s.lights.begin() + 1);
    Planner planner(s, PlanDesc{});
    EXPECT_FALSE(planner.update(0).surfaces[0].white);
    const Plan& p = planner.update(0);
    EXPECT_EQ(p.surfaces[0].saturated, 0);
    EXPECT_EQ(p.surfaces[0].reaching, int(lightsOf(p, 0).size()) + p.surfaces[0].faded_count);
  }
  // Too dim to take a quarter past the margin (0.8 x 200 / 205 as a map
  // light counts for less than 1): nothing is dropped.
  {
    const Scene s = lucent::test::saturatedHalves(200);
    Planner planner(s, PlanDesc{});
    EXPECT_EQ(planner.update(0).surfaces[0].saturated, 0);
  }
}

TEST(Planner, ALightDrawnPerPixelCountsNearlyWholeForSaturation) {
  // saturatedFloor(4) takes the far corners to 0.8 x 0.39 x 4 = 1.25: short
  // of the margin a map light needs (1.5), but past 1 with room for the
  // passes' rounding. With 8-bit maps the light (b = 4 on albedo 0.8) is
  // drawn per pixel, the contract itself, so it is counted nearly whole
  // and the 20 others are dropped; in mediump it is not.
  // (auto would draw it white: counted exact, 1.25 is past 1.)
  const Scene s = lucent::test::saturatedFloor(4);
  PlanDesc d;
  d.l8_maps = true;
  d.white = false;
  {
    Planner planner(s, d);
    const Plan& p = planner.update(0);
    EXPECT_EQ(p.surfaces[0].saturated, 20);
    EXPECT_EQ(lightsOf(p, 0), std::vector<int>{0});
    EXPECT_EQ(p.passes[p.surfaces[0].first_pass].kind, PassKind::pixel);
  }
  d.per_pixel_highp = false;
  {
    Planner planner(s, d);
    EXPECT_EQ(planner.update(0).surfaces[0].saturated, 0);
  }
  // With float maps it is a map light: counted a third off, short of 1.
  {
    PlanDesc f;
    f.white = false;
    Planner planner(s, f);
    EXPECT_EQ(planner.update(0).surfaces[0].saturated, 0);
  }
}

TEST(Planner, LightsASaturatedSurfaceCannotShowAreLeftOut) {
  // docs/planner.md, "Saturated surfaces": where the ambient and a few
  // lights take clamp(albedo x E) to 1 all over a surface, the other lights
  // change none of its pixels; they are not drawn, and not faded.
  // (Not white here: Planner.AWhiteSurfaceDrawsNoLight.)
  PlanDesc kept;
  kept.white = false;
  for (const Method m : {Method::automatic, Method::multi}) {
    PlanDesc d = kept;
    d.method = m;
    const Scene s = lucent::test::saturatedFloor(50);
    Planner planner(s, d);
    const Plan& p = planner.update(0);
    const SurfacePlan& sp = p.surfaces[0];
    EXPECT_FALSE(sp.white) << methodName(m);
    EXPECT_EQ(sp.reaching, 21) << methodName(m);
    EXPECT_EQ(sp.saturated, 20) << methodName(m);
    EXPECT_EQ(p.totals.saturated, 20) << methodName(m);
    EXPECT_EQ(sp.faded_count, 0) << methodName(m);
    EXPECT_EQ(lightsOf(p, 0), std::vector<int>{0}) << methodName(m);
  }
  // Where the bright light leaves the far corners below the margin (0.8 x
  // 0.39 x 4 = 1.25 < 1.5), every light is drawn.
  {
    const Scene s = lucent::test::saturatedFloor(4);
    Planner planner(s, kept);
    const Plan& p = planner.update(0);
    EXPECT_EQ(p.surfaces[0].saturated, 0);
    EXPECT_EQ(p.surfaces[0].reaching, int(lightsOf(p, 0).size()) + p.surfaces[0].faded_count);
  }
  // A spot counts where the whole floor is inside 0.9 of its cone: the far
  // corners are 67 degrees off its axis.
  for (const double cutoff : {80.0, 70.0}) {
    Scene s = lucent::test::saturatedFloor(50);
    s.lights[0].type = LightType::spot;
    s.lights[0].direction = {0, -1, 0};
    s.lights[0].cutoff_deg = cutoff;
    Planner planner(s, kept);
    EXPECT_EQ(planner.update(0).surfaces[0].saturated, cutoff == 80.0 ? 20 : 0) << cutoff;
  }
  // A texture's darkest texel bounds the albedo: one black texel, no drop.
  {
    Scene s = lucent::test::saturatedFloor(50);
    auto image = std::make_shared<Image>(2, 2);
    std::fill(image->rgba.begin(), image->rgba.end(), std::uint8_t(255));
    image->at(1, 1)[0] = 0;
    s.materials[0].texture = image;
    Planner planner(s, kept);
    EXPECT_EQ(planner.update(0).surfaces[0].saturated, 0);
  }
  // A base colour of 0 in a channel keeps that channel 0: it needs nothing.
  {
    Scene s = lucent::test::saturatedFloor(50);
    s.materials[0].base_color = {0.8, 0, 0.8};
    Planner planner(s, kept);
    EXPECT_EQ(planner.update(0).surfaces[0].saturated, 20);
  }
}

TEST(Planner, AWhiteSurfaceDrawsNoLight) {
  // docs/planner.md, "White surfaces": under auto, where the ambient and
  // every light at its exact least take albedo x E a level past 1 in each
  // channel the surface has, no light pass is drawn (its base pass draws
  // it white) and every light counts as saturated. saturatedFloor(4): the
  // far corners at 0.8 x 0.39 x 4 = 1.25.
  {
    const Scene s = lucent::test::saturatedFloor(4);
    Planner planner(s, PlanDesc{});
    const Plan& p = planner.update(0);
    const SurfacePlan& sp = p.surfaces[0];
    EXPECT_TRUE(sp.white);
    EXPECT_EQ(sp.pass_count, 0);
    EXPECT_EQ(sp.saturated, 21);
    EXPECT_EQ(sp.faded_count, 0);
    EXPECT_EQ(sp.estimated_error, 1);
    EXPECT_EQ(p.totals.white, 1);
    EXPECT_EQ(p.totals.passes, 0);
  }
  // multi, and auto with the switch off, draw lights (all of them here:
  // counted a third off, 1.25 is short of what map lights need).
  {
    PlanDesc multi;
    multi.method = Method::multi;
    PlanDesc off;
    off.white = false;
    for (const PlanDesc& d : {multi, off}) {
      const Scene s = lucent::test::saturatedFloor(4);
      Planner planner(s, d);
      const Plan& p = planner.update(0);
      EXPECT_FALSE(p.surfaces[0].white) << methodName(d.method);
      EXPECT_GT(p.surfaces[0].pass_count, 0) << methodName(d.method);
      EXPECT_EQ(p.totals.white, 0) << methodName(d.method);
    }
  }
  // A level past 1, or 4 where per-pixel passes are mediump (the reference
  // drawn so must clamp it too). With the whole floor in view the quad
  // decides: its far corners at 0.8 x 0.39 x b, and the faint lights' few
  // thousandths. At 3.22 that is 1.009: white in highp only. At 3, 0.94.
  for (const double b : {3.0, 3.22})
    for (const bool highp : {true, false}) {
      Scene s = lucent::test::saturatedFloor(b);
      s.camera.position = {0, 40, 1};
      PlanDesc d;
      d.per_pixel_highp = highp;
      Planner planner(s, d);
      EXPECT_EQ(planner.update(0).surfaces[0].white, b > 3.1 && highp) << b << (highp ? " highp" : " mediump");
    }
  // One light alone whitens it too.
  {
    Scene s = lucent::test::saturatedFloor(4);
    s.lights.resize(1);
    Planner planner(s, PlanDesc{});
    const Plan& p = planner.update(0);
    EXPECT_TRUE(p.surfaces[0].white);
    EXPECT_EQ(p.surfaces[0].saturated, 1);
  }
  // A base colour of 0 in a channel keeps it 0: the others decide.
  {
    Scene s = lucent::test::saturatedFloor(4);
    s.materials[0].base_color = {0.8, 0, 0.8};
    Planner planner(s, PlanDesc{});
    EXPECT_TRUE(planner.update(0).surfaces[0].white);
  }
  // A texture's darkest texel bounds the albedo: one texel black in red.
  {
    Scene s = lucent::test::saturatedFloor(50);
    auto image = std::make_shared<Image>(2, 2);
    std::fill(image->rgba.begin(), image->rgba.end(), std::uint8_t(255));
    image->at(1, 1)[0] = 0;
    s.materials[0].texture = image;
    Planner planner(s, PlanDesc{});
    EXPECT_FALSE(planner.update(0).surfaces[0].white);
  }
  // An albedo too dark for the base pass's kWhiteAmbient to clamp to 1
  // (1e-4 x 8192 < 2), however bright its lights: not white.
  {
    Scene s = lucent::test::saturatedFloor(1e6);
    s.materials[0].base_color = glm::dvec3(1e-4);
    Planner planner(s, PlanDesc{});
    EXPECT_FALSE(planner.update(0).surfaces[0].white);
  }
}

namespace {
// A tile beside its surface's merge keeps what the merge misses in its
// estimate, whatever its own lights take (maps or per pixel): the merge's
// texels t apart miss a light at height h by kappa (t / h)^2 / 2 of its
// peak (docs/accuracy.md, "The estimate"). Tiles whose lights all went
// per pixel left it out (corpus seed 2000084: estimated 1, measured 8).
TEST(Planner, ATileBesideAMergeCountsTheMergesMisses) {
  Scene s = lucent::test::greyFloor(10, 0.8);
  s.camera.position = {0, 8, 8};
  s.camera.target = {0, 0, 0};
  Light still;  // constant attenuation: kappa = 1/2
  still.position = {0.3, 0.5, 0.2};
  still.color = {0.5, 0.5, 0.5};
  still.attenuation = {1, 0, 0};
  still.is_static = true;
  s.lights.push_back(still);
  unsigned state = 5;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24);
  };
  for (int i = 0; i < 40; ++i) {  // small and moving, more than a pass holds: tiles
    Light l;
    l.color = {0.03, 0.03, 0.03};
    l.attenuation = {1, 0, 600};
    l.orbit.enabled = true;
    l.orbit.center = {-4.5 + 9 * next(), 0.1 + 0.3 * next(), -4.5 + 9 * next()};
    l.orbit.radius = 0.2;
    l.orbit.period_frames = 100 + i % 7;
    s.lights.push_back(l);
  }
  PlanDesc d;
  d.merged_texels_per_height = 3;  // a coarse merge, whose texels miss the still light
  d.reference_lights_per_pass = 32;
  d.costs.pixel_light_ns = d.costs.pixel_fragment_ns = 0;  // a device where per pixel costs nothing more: tiles take it
  Planner planner(s, d);
  const Plan& plan = planner.update(3);
  const SurfacePlan& sp = plan.surfaces[0];
  ASSERT_EQ(sp.kind, PassKind::merged);
  ASSERT_GT(sp.tile_count, 1);
  const double t = std::max(10.0 / (sp.merged_width - 2), 10.0 / (sp.merged_height - 2));
  const double h = 0.5;
  const double miss = 255.0 * 0.8 * 0.5 * std::min(1.0, 0.5 * (t / h) * (t / h) / 2);
  ASSERT_GT(miss, 1);  // enough to see
  int per_pixel = 0;  // tiles whose passes are all per pixel
  for (int k = sp.first_tile; k < sp.first_tile + sp.tile_count; ++k) {
    const PlannedTile& tile = plan.tiles[size_t(k)];
    EXPECT_GE(tile.estimated_error, std::floor(miss) + 1) << "tile " << k << " t " << t;
    bool all = tile.pass_count > 0;
    for (int i = tile.first_pass; i < tile.first_pass + tile.pass_count; ++i)
      all = all && plan.passes[size_t(i)].kind == PassKind::pixel;
    per_pixel += all;
  }
  EXPECT_GT(per_pixel, 0);  // the case that left it out
}
}  // namespace

namespace {
// A spot whose cookie misses its lobe by more than a map may miss its
// falloff (kMapPixelLevels) is lit per pixel by the light-map methods, as
// a light its map cannot draw is: a cookie is point-sampled texels d apart
// and misses n d^2 / 4 of the peak near the axis (docs/accuracy.md, "The
// estimate"; corpus seed 2000274, multi p99.9 162).
TEST(Planner, ASpotItsCookieMissesGoesPerPixel) {
  // Its axis on the floor, or past the floor's edge with the lobe's flank
  // on it (which bends by up to 0.45 of the axis' bend).
  for (const bool flank : {false, true})
    for (const double exponent : {128.0, 1.0}) {
      Scene s = lucent::test::greyFloor(12, 0.8);
      Light spot;  // seed 2000084's light 3
      spot.type = LightType::spot;
      spot.position = flank ? glm::dvec3(5.9, 1.81, 0) : glm::dvec3(-1, 1.81, 0);
      spot.direction = flank ? glm::normalize(glm::dvec3(1, -0.5, 0)) : glm::dvec3(-0.057, -0.966, -0.252);
      spot.cutoff_deg = 76.5;
      spot.exponent = exponent;
      spot.color = {11.3, 11.3, 11.3};
      spot.attenuation = {3.75, 0, 1.54};
      s.lights.push_back(spot);
      for (const Method method : {Method::multi, Method::automatic}) {
        PlanDesc d;
        d.method = method;
        Planner planner(s, d);
        const Plan& plan = planner.update(0);
        const SurfacePlan& sp = plan.surfaces[0];
        ASSERT_EQ(sp.pass_count, 1) << exponent;
        // Not from its cookie: per pixel (auto may merge it instead, where
        // the merge's texels hold it: a still light).
        const PassKind kind = plan.passes[size_t(sp.first_pass)].kind;
        const std::string what =
            "exponent " + std::to_string(exponent) + (flank ? " flank " : " axis ") + methodName(method);
        if (exponent > 64) {
          EXPECT_TRUE(kind == PassKind::pixel || (method == Method::automatic && kind == PassKind::merged)) << what;
        } else if (method == Method::multi) {
          EXPECT_EQ(kind, PassKind::map) << what;
        }
      }
    }
}
}  // namespace
