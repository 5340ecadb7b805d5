// The planner's phases, each run on its own (lighting/planner.hpp, "The
// phases"; docs/architecture.md, "The pass planner"): a planner plans its
// frame once, then a test runs one surface's phases up to the one it checks.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "lighting/light_math.hpp"
#include "lighting/planner.hpp"

namespace {

using namespace lucent::render;

// A 10 x 10 floor facing +y (its (a, b) run along +x and -z).
Scene floorScene() {
  Scene s;
  s.materials.push_back(Material{});
  Surface floor;
  floor.quad = {{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  s.surfaces = {floor};
  return s;
}

Light pointAt(glm::dvec3 p, double color = 1, glm::dvec3 k = {0, 0, 1}) {
  Light l;
  l.position = p;
  l.color = glm::dvec3(color);
  l.attenuation = k;
  return l;
}

PlanDesc descFor(Method m, int budget = 0, int per_pass = 0) {
  PlanDesc d;
  d.method = m;
  d.budget = budget;
  d.lights_per_pass = per_pass;
  return d;
}

// The surface's phases from its beginning through `last` (1: gather, 2:
// footprints, 3: rank, 4: choose, 5: fade, 6: estimate, 7: pack).
Planner::SurfaceWork runPhases(Planner& p, int last) {
  (void)p.update(0);
  Planner::SurfaceWork w = p.beginSurface(0);
  if (last >= 1) p.gather(w);
  if (last >= 2) p.footprints(w);
  if (last >= 3) p.rank(w);
  if (last >= 4) p.choose(w);
  if (last >= 5) p.fade(w);
  if (last >= 6) p.estimate(w);
  if (last >= 7) p.pack(w);
  return w;
}

std::set<int> lightsOf(const std::vector<Planner::Candidate>& cs) {
  std::set<int> out;
  for (const auto& c : cs) out.insert(c.light < 0 ? -1 - c.light : c.light);
  return out;
}

TEST(PlannerPhases, GatherTakesTheLightsThatReachTheSurfaceInFront) {
  Scene s = floorScene();
  Light spot_up = pointAt({1, 1, 1});
  spot_up.type = LightType::spot;
  spot_up.direction = {0, 1, 0};  // its cone points away from the floor
  spot_up.cutoff_deg = 30;
  s.lights = {pointAt({0, 1, 0}),                  // over the floor's centre
              pointAt({0, -1, 0}),                 // under it
              pointAt({500, 1, 0}, 0.2, {1, 0, 4}),  // far past its reach
              spot_up};
  Planner p(s, descFor(Method::multi));
  const Planner::SurfaceWork w = runPhases(p, 1);
  ASSERT_EQ(p.candidates().size(), 1u);
  const Planner::Candidate& c = p.candidates()[0];
  EXPECT_EQ(c.light, 0);
  EXPECT_DOUBLE_EQ(c.h, 1.0);
  EXPECT_NEAR(c.ab.x, 0.5, 1e-12);
  EXPECT_NEAR(c.ab.y, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(c.peak, 1.0);  // c * (h / d) / att(d) at its foot: 1 / 1^2
  EXPECT_EQ(c.pass, PassKind::map);
  // The far light is counted as cut (at most eps), its tail summed.
  EXPECT_EQ(w.below_cutoff, 1);
  EXPECT_GT(w.tails, 0.0);
  EXPECT_LE(w.tails, p.cutoff());
}

TEST(PlannerPhases, FootprintsHoldEachLightsReachOnThePlane) {
  Scene s = floorScene();
  s.lights = {pointAt({-4, 0.5, 4}, 0.5, {1, 0, 32}), pointAt({0, 1, 0}, 0.5, {1, 0, 32})};
  Planner p(s, descFor(Method::multi));
  (void)runPhases(p, 2);
  ASSERT_EQ(p.candidates().size(), 2u);
  for (const Planner::Candidate& c : p.candidates()) {
    // The disc where the light on the plane falls below the cut-off, in
    // (a, b): it holds the light's foot and reaches r = sqrt(R^2 - h^2)
    // (over 10 m) each way, R its planeReach (within its sphere's cut).
    const Light& l = s.lights[c.light];
    const double R = planeReach(l.attenuation, maxChannel(l.color), c.h, p.cutoff());
    EXPECT_LT(R, influenceRadius(l, p.cutoff()));
    const double r = std::sqrt(R * R - c.h * c.h) / 10.0;
    EXPECT_LE(c.lo.x, c.ab.x);
    EXPECT_GE(c.hi.x, c.ab.x);
    EXPECT_NEAR(c.hi.x, std::min(c.ab.x + r, 1.0), 1e-9);
    EXPECT_NEAR(c.lo.y, std::max(c.ab.y - r, 0.0), 1e-9);
    EXPECT_LT(c.hi.x - c.lo.x, 1.0);  // each a part of the floor, so its passes clip
  }
}

TEST(PlannerPhases, RankPutsTheBrightestFirstAndTiesByIndex) {
  Scene s = floorScene();
  // Peaks 1 / h^2 at their feet: lights 1 and 3 tie.
  s.lights = {pointAt({-2, 3, 0}), pointAt({2, 1, 2}), pointAt({0, 2, 0}), pointAt({-2, 1, -2}),
              pointAt({3, 4, 3})};
  Planner p(s, descFor(Method::multi, 1, 1));  // one pass of one light: they cannot all fit
  (void)runPhases(p, 3);
  std::vector<int> order;
  for (const Planner::Candidate& c : p.candidates()) order.push_back(c.light);
  EXPECT_EQ(order, (std::vector<int>{1, 3, 2, 0, 4}));
}

TEST(PlannerPhases, ChooseMergesWhatTheMethodMerges) {
  Scene s = floorScene();
  s.lights = {pointAt({-2, 1, 0}), pointAt({2, 1, 0})};
  s.lights[1].is_static = true;
  {
    Planner merged(s, descFor(Method::merged));
    const Planner::SurfaceWork w = runPhases(merged, 4);
    EXPECT_EQ(w.merged, 2);  // every soft light
    EXPECT_EQ(merged.plan().passes.back().kind, PassKind::merged);
    EXPECT_EQ(merged.plan().surfaces[0].kind, PassKind::merged);
    EXPECT_EQ(w.budget, kDefaultBudget - 1);  // the merge is a pass of the budget
  }
  {
    Planner multi(s, descFor(Method::multi));
    const Planner::SurfaceWork w = runPhases(multi, 4);
    EXPECT_EQ(w.merged, 0);
    EXPECT_EQ(multi.plan().surfaces[0].kind, PassKind::map);
    EXPECT_EQ(w.budget, kDefaultBudget);
  }
  {
    // auto: one static light beside a moving one costs less in one pass of
    // both (folded into the base) than merged beside a pass: no merge.
    Planner automatic(s, descFor(Method::automatic));
    const Planner::SurfaceWork w = runPhases(automatic, 4);
    ASSERT_FALSE(w.all_per_pixel);
    EXPECT_TRUE(w.skip_merge);
    EXPECT_EQ(w.merged, 0);
  }
  {
    // Eight static lights and the moving one: two passes unmerged, so the
    // merge pays, and it takes the static lights alone.
    for (int i = 0; i < 8; ++i) {
      s.lights.push_back(pointAt({-3 + 0.8 * i, 1.5, 1}));
      s.lights.back().is_static = true;
    }
    s.lights.erase(s.lights.begin() + 1);  // light 0 moves; 1 to 8 are static
    Planner automatic(s, descFor(Method::automatic));
    const Planner::SurfaceWork w = runPhases(automatic, 4);
    ASSERT_FALSE(w.all_per_pixel);
    EXPECT_FALSE(w.skip_merge);
    EXPECT_EQ(w.merged, 8);  // the static lights alone
    for (const Planner::Candidate& c : automatic.candidates()) EXPECT_EQ(c.light < 0, c.light != 0) << c.light;
  }
}

TEST(PlannerPhases, FadeTakesLightsInRankOrderWhileTheyFitAndFadesTheRest) {
  Scene s = floorScene();
  // Peaks 1, 1/4, 1/16, 1/64 at their feet, far apart.
  s.lights = {pointAt({-3, 1, 3}), pointAt({3, 2, 3}), pointAt({-3, 4, -3}), pointAt({3, 8, -3})};
  Planner p(s, descFor(Method::multi, 2, 1));  // two passes of one light
  Planner::SurfaceWork w = runPhases(p, 4);
  const double before = w.left_out;  // what gather counted past the lights' reach
  p.fade(w);
  const auto& cs = p.candidates();
  ASSERT_EQ(cs.size(), 4u);
  EXPECT_TRUE(cs[0].in && cs[1].in);
  EXPECT_FALSE(cs[2].in || cs[3].in);
  EXPECT_DOUBLE_EQ(w.threshold, cs[2].peak);
  // Light 1 is 4x the threshold, past the fade band: whole. 2 and 3 are out.
  EXPECT_FLOAT_EQ(w.weightOf(cs[1].peak), 1.f);
  const Plan& plan = p.plan();
  const SurfacePlan& sp = plan.surfaces[0];
  std::set<int> faded(plan.faded.begin() + sp.first_faded, plan.faded.begin() + sp.first_faded + sp.faded_count);
  EXPECT_EQ(faded, (std::set<int>{2, 3}));
  EXPECT_NEAR(w.left_out - before, cs[2].peak + cs[3].peak, 1e-12);
}

TEST(PlannerPhases, EstimateCountsAnEightBitMapsHalfStepPerLight) {
  // Eight map lights of peak 1 on a white floor: 8-bit maps round each to
  // half of 1/255, 0.5 x 8 = 4 levels more than half-float maps.
  Scene s = floorScene();
  for (int i = 0; i < 8; ++i) s.lights.push_back(pointAt({-4.0 + i, 1, 4.0 - i}, 1, {0, 0, 1}));
  double estimate[2];
  for (bool l8 : {false, true}) {
    PlanDesc d = descFor(Method::multi);
    d.l8_maps = l8;
    Planner p(s, d);
    const Planner::SurfaceWork w = runPhases(p, 6);
    for (const Planner::Candidate& c : p.candidates()) ASSERT_EQ(c.pass, PassKind::map);
    EXPECT_FALSE(w.maps_per_pixel);
    estimate[l8] = p.plan().surfaces[0].estimated_error;
  }
  EXPECT_GE(estimate[1] - estimate[0], 3);
  EXPECT_LE(estimate[1] - estimate[0], 5);
}

TEST(PlannerPhases, PackFillsPassesSpotsFirstWithinTheirSlots) {
  Scene s = floorScene();
  for (int i = 0; i < 7; ++i) s.lights.push_back(pointAt({-4.0 + 1.2 * i, 1, -3.0 + i}));
  for (int i = 0; i < 2; ++i) {
    Light spot = pointAt({-2.0 + 4 * i, 2, 0});
    spot.type = LightType::spot;
    spot.direction = {0, -1, 0};
    spot.cutoff_deg = 30;
    s.lights.push_back(spot);
  }
  constexpr int K = 3;
  Planner p(s, descFor(Method::multi, 16, K));
  (void)runPhases(p, 7);
  const Plan& plan = p.plan();
  const SurfacePlan& sp = plan.surfaces[0];
  std::multiset<int> drawn;
  int spots = 0;
  for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
    const PlannedPass& pass = plan.passes[i];
    ASSERT_EQ(pass.kind, PassKind::map);
    EXPECT_LE(pass.count + pass.spots, K) << i;  // a spot takes two slots
    for (int k = 0; k < pass.count; ++k) {
      const int l = plan.lights[pass.first + k].light;
      drawn.insert(l);
      // The pass's spots come first.
      EXPECT_EQ(s.lights[l].type == LightType::spot, k < pass.spots) << i << " " << k;
    }
    spots += pass.spots;
  }
  EXPECT_EQ(spots, 2);
  EXPECT_EQ(drawn, (std::multiset<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));  // each once
  EXPECT_EQ(lightsOf(p.candidates()), (std::set<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

}  // namespace
