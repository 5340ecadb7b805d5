// Tiles (docs/planner.md, "Tiles"): a surface whose lights need more than
// one pass is cut into window tiles where that pays; each tile's passes hold
// the lights that reach it, under a budget of its own.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "lighting/light_math.hpp"
#include "lighting/planner.hpp"
#include "lighting/texgen.hpp"
#include "support/plan_checks.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent::render;
using lucent::kDefaultHeight;
using lucent::kDefaultWidth;

// n small lights over manyLightFloor's 40 x 40 floor: each reaches about
// 1.4 of it, 7 or so over any point.
Scene smallLightFloor(int n) {
  Scene s = lucent::test::manyLightFloor(n);
  for (Light& l : s.lights) {
    l.color = glm::dvec3(0.03);
    l.attenuation = {1, 0, 100};
  }
  return s;
}

PlanDesc multi(int budget = 0, bool tiles = true) {
  PlanDesc d;
  d.method = Method::multi;
  d.budget = budget;
  d.tiles = tiles;
  return d;
}

// The floor's point under the centre of window pixel (x, y), y up.
bool floorPoint(const CameraMatrices& cam, int x, int y, glm::dvec3& p) {
  const Ray r = pixelRay(cam, x, kDefaultHeight - 1 - y, kDefaultWidth, kDefaultHeight);
  if (!(r.dir.y < 0)) return false;
  p = r.origin + (-r.origin.y / r.dir.y) * r.dir;
  return std::abs(p.x) <= 20 && std::abs(p.z) <= 20;
}

TEST(Tiles, CoverTheSurfaceOnceAndHoldEveryLightThatReachesThem) {
  const Scene s = smallLightFloor(400);
  Planner planner(s, multi());
  const Plan& plan = planner.update(0);
  const SurfacePlan& sp = plan.surfaces[0];
  ASSERT_GT(sp.tile_count, 1);
  EXPECT_EQ(plan.totals.tiles, sp.tile_count);
  // The tiles cover the floor's window box, none overlapping another.
  const CameraMatrices cam = cameraMatrices(s.camera, kDefaultWidth, kDefaultHeight);
  PixelBox all;
  ASSERT_TRUE(pixelBoxOf(cam, kDefaultWidth, kDefaultHeight, s.surfaces[0].quad, {0, 0}, {1, 1}, all));
  double area = 0;
  for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) {
    const PixelBox& b = plan.tiles[t].box;
    area += b.area();
    EXPECT_EQ(intersect(b, all).area(), b.area());
    for (int u = t + 1; u < sp.first_tile + sp.tile_count; ++u) EXPECT_TRUE(intersect(b, plan.tiles[u].box).empty());
  }
  EXPECT_EQ(area, all.area());
  // At pixels of each tile, every light that reaches the floor there is in
  // one of the tile's passes (none faded at this budget), and each pass
  // draws inside its tile.
  const double eps = planner.cutoff();
  const glm::dvec3 n = surfaceFrame(s.surfaces[0].quad).n;
  int checked = 0;
  for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) {
    const PlannedTile& tile = plan.tiles[t];
    EXPECT_LE(tile.pass_count, plan.budget);
    EXPECT_EQ(tile.faded, 0);
    std::set<int> drawn;
    for (int i = tile.first_pass; i < tile.first_pass + tile.pass_count; ++i) {
      EXPECT_EQ(plan.passes[i].tile, t);
      for (int k = 0; k < plan.passes[i].count; ++k) drawn.insert(plan.lights[plan.passes[i].first + k].light);
    }
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; j <= 4; ++j) {
        const int x = tile.box.x0 + (tile.box.x1 - 1 - tile.box.x0) * i / 4;
        const int y = tile.box.y0 + (tile.box.y1 - 1 - tile.box.y0) * j / 4;
        glm::dvec3 p;
        if (!floorPoint(cam, x, y, p)) continue;
        for (size_t l = 0; l < s.lights.size(); ++l) {
          // The contract's c (n.l) / att(d) there, above the cut-off.
          const glm::dvec3 to = s.lights[l].position - p;
          const double d = glm::length(to);
          const double on_floor = maxChannel(s.lights[l].color) * std::max(glm::dot(n, to) / d, 0.0) /
                                  attenuationAt(s.lights[l].attenuation, d);
          if (!(on_floor > eps)) continue;
          ++checked;
          EXPECT_TRUE(drawn.count(int(l))) << "light " << l << " reaches pixel (" << x << ", " << y << ") of tile " << t;
        }
      }
  }
  EXPECT_GT(checked, 100);
}

TEST(Tiles, TheBudgetHoldsPerTileSoOnlyFullTilesFade) {
  // 2000 small lights: one budget over the floor fades all but 56; a
  // budget a tile fades none in a tile whose lights fit it.
  const Scene s = smallLightFloor(2000);
  Planner whole(s, multi(8, false));
  EXPECT_GE(whole.update(0).totals.faded, 2000 - 8 * kMaxMultiLights);
  Planner tiled(s, multi(8));
  const Plan& plan = tiled.update(0);
  EXPECT_GT(plan.totals.tiles, 16);
  // (Far off, a tile of the least size still holds more: those fade.)
  for (const PlannedTile& t : plan.tiles) {
    EXPECT_LE(t.pass_count, 8);
    if (t.lights <= 8 * kMaxMultiLights) {
      EXPECT_EQ(t.faded, 0);
    }
  }
  EXPECT_LT(plan.totals.faded, 100);
  // At a budget of one pass a tile, only tiles of more than 7 lights fade,
  // and only their own.
  Planner one(s, multi(1));
  const Plan& p1 = one.update(0);
  int full = 0;
  for (const PlannedTile& t : p1.tiles) {
    EXPECT_LE(t.pass_count, 1);
    if (t.lights <= kMaxMultiLights) {
      EXPECT_EQ(t.faded, 0);
    }
    full += t.lights > kMaxMultiLights;
  }
  EXPECT_GT(full, 0);
  EXPECT_GT(p1.totals.faded, 0);
}

TEST(Tiles, StaticLightsPastTheMergesCapAreTiledNotFaded) {
  // A merge takes at most 256 lights (a merge evaluates each per texel);
  // the rest of 2000 static ones are drawn in tiles, as moving ones are,
  // and fade only where a tile's budget is full (tile_small_2000 once its
  // lights had stood still: 1066 pairs faded over one budget).
  Scene s = lucent::assets::loadScene(lucent::test::sourcePath("tests/scenes/tile_small_2000.json")).value();
  for (Light& l : s.lights) l.is_static = true;
  for (const Method m : {Method::merged, Method::automatic}) {
    PlanDesc d;
    d.method = m;
    Planner planner(s, d);
    const Plan& plan = planner.update(0);
    const SurfacePlan& sp = plan.surfaces[0];
    ASSERT_GT(sp.pass_count, 0);
    const PlannedPass& merge = plan.passes[sp.first_pass];
    EXPECT_EQ(merge.kind, PassKind::merged) << methodName(m);
    EXPECT_EQ(merge.count, 256) << methodName(m);
    EXPECT_GT(sp.tile_count, 16) << methodName(m);
    int fit = 0;
    for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) {
      const PlannedTile& tile = plan.tiles[t];
      EXPECT_LE(tile.pass_count, plan.budget - 1);  // the merge's draw is one of the budget
      if (tile.lights <= (plan.budget - 1) * plan.lights_per_pass) {
        ++fit;
        EXPECT_EQ(tile.faded, 0) << methodName(m) << " tile " << t;
      }
    }
    EXPECT_GT(fit, sp.tile_count / 2) << methodName(m);
    EXPECT_LT(plan.totals.faded, 100) << methodName(m);
  }
}

TEST(Tiles, OnlyWhereTheyPay) {
  // One pass of lights: no tiles. Lights that each cover the whole floor:
  // halves would hold the same lights, so cutting only adds draws.
  const Scene seven = smallLightFloor(kMaxMultiLights);  // outlives the planner
  Planner few(seven, multi());
  EXPECT_EQ(few.update(0).totals.tiles, 0);
  Scene wide = lucent::test::manyLightFloor(30);
  for (Light& l : wide.lights) l.position.y = 30, l.color = glm::dvec3(2);  // far above, reaching all of it
  Planner broad(wide, multi());
  const Plan& p = broad.update(0);
  EXPECT_GT(p.surfaces[0].pass_count, 1);
  EXPECT_EQ(p.totals.tiles, 0);
}

PlanDesc batching() {
  PlanDesc d;  // auto
  d.batches = true;
  return d;
}

TEST(Batches, ADenseFloorTakesOneBatchOfEveryLightWhereItCostsLessThanItsTiles) {
  // docs/planner.md, "Batches": 2000 small lights. In tiles, most of them
  // fade where tiles' budgets are full; one batch pass holds them all.
  // At 200 x 120 (as in the GL test of it), where the tiles crowd.
  const Scene s = lucent::test::manyLightFloor(2000, 0.004);
  PlanDesc small;
  small.width = 200, small.height = 120;
  Planner tiled(s, small);
  const Plan& t = tiled.update(0);
  ASSERT_GT(t.totals.tiles, 1);
  EXPECT_GT(t.totals.faded, 0);
  PlanDesc d = batching();
  d.width = 200, d.height = 120;
  Planner batched(s, d);
  const Plan& b = batched.update(0);
  const SurfacePlan& sp = b.surfaces[0];
  ASSERT_EQ(sp.kind, PassKind::batch);
  ASSERT_EQ(sp.pass_count, 1);
  const PlannedPass& pass = b.passes[sp.first_pass];
  EXPECT_EQ(pass.kind, PassKind::batch);
  EXPECT_EQ(pass.count, sp.reaching);
  EXPECT_EQ(b.totals.faded, 0);
  EXPECT_EQ(b.totals.tiles, 0);
  // Each light once, at full weight.
  std::set<int> lights;
  for (int k = pass.first; k < pass.first + pass.count; ++k) {
    EXPECT_EQ(b.lights[k].weight, 1.f);
    lights.insert(b.lights[k].light);
  }
  EXPECT_EQ(int(lights.size()), pass.count);
  EXPECT_LE(sp.estimated_error, t.surfaces[0].estimated_error);
}

TEST(Batches, OnlyAutoOnlyMapPointLightsAndOnlyWhereTheyPay) {
  const Scene dense = smallLightFloor(2000);
  PlanDesc m = batching();
  m.method = Method::multi;
  Planner multi_planner(dense, m);
  EXPECT_NE(multi_planner.update(0).surfaces[0].kind, PassKind::batch);
  // A spot among them (a cookie a pass): the spot in a pass before the
  // batch (it may fold into the base), the point lights in the batch.
  Scene spot = dense;
  spot.lights[0].type = LightType::spot;
  spot.lights[0].direction = {0, -1, 0};
  spot.lights[0].cutoff_deg = 40;
  Planner spot_planner(spot, batching());
  lucent::test::expectSpotBesideBatch(spot_planner.update(0), 0);
  if (HasFatalFailure()) return;
  // Where the tiles cost less: with fragments free, a batch costs its
  // clear, its adding pass and its draws, and two passes of lights less.
  const Scene few = smallLightFloor(2 * kMaxMultiLights);
  PlanDesc free_fragments = batching();
  free_fragments.costs.fetch_ns = free_fragments.costs.blend_ns = free_fragments.costs.fragment_ns = 0;
  Planner few_planner(few, free_fragments);
  EXPECT_NE(few_planner.update(0).surfaces[0].kind, PassKind::batch);
  // With the built-in profile, these few small lights far apart cost less
  // a pass each (auto's split passes, over their own footprints) than the
  // batch's adding pass over their union box.
  Planner priced(few, batching());
  const Plan& few_plan = priced.update(0);
  EXPECT_NE(few_plan.surfaces[0].kind, PassKind::batch);
  const SurfacePlan& few_floor = few_plan.surfaces[0];
  EXPECT_GT(few_floor.pass_count, (few_floor.reaching + kMaxMultiLights - 1) / kMaxMultiLights);
  // 2000 of them do batch: passes within the budget cannot hold them.
  Planner dense_planner(dense, batching());
  EXPECT_EQ(dense_planner.update(0).surfaces[0].kind, PassKind::batch);
}

}  // namespace
