// The CPU evaluator on hand-worked cases (docs/architecture.md, "The lighting contract").
#include <cmath>

#include <gtest/gtest.h>

#include "lighting/evaluator.hpp"

namespace {

using namespace lucent::render;

const glm::dvec3 kUp(0, 1, 0);

Light point(glm::dvec3 pos, glm::dvec3 att, glm::dvec3 color = glm::dvec3(1)) {
  Light l;
  l.position = pos;
  l.attenuation = att;
  l.color = color;
  return l;
}

TEST(Evaluator, LightStraightAbovePlane) {
  // d = h = 2, n.l = 1: I = c / (kc + kl*2 + kq*4).
  const Light l = point({0, 2, 0}, {0.5, 0.25, 0.125}, {1, 0.5, 0.25});
  const glm::dvec3 e = lightContribution(l, l.position, {0, 0, 0}, kUp);
  const double denom = 0.5 + 0.25 * 2 + 0.125 * 4;
  EXPECT_DOUBLE_EQ(e.r, 1.0 / denom);
  EXPECT_DOUBLE_EQ(e.g, 0.5 / denom);
  EXPECT_DOUBLE_EQ(e.b, 0.25 / denom);
}

TEST(Evaluator, OffsetPointFollowsCosineAndDistance) {
  // Light at height 3, point 4 away in the plane: d = 5, n.l = 3/5.
  const Light l = point({4, 3, 0}, {0, 0, 1});
  const glm::dvec3 e = lightContribution(l, l.position, {0, 0, 0}, kUp);
  EXPECT_NEAR(e.r, (3.0 / 5.0) / 25.0, 1e-15);
}

TEST(Evaluator, GrazingLightGivesNothing) {
  const Light l = point({5, 0, 0}, {1, 0, 0});
  EXPECT_EQ(lightContribution(l, l.position, {0, 0, 0}, kUp), glm::dvec3(0));
  // Barely above: n.l = sin(angle) ~ 1e-3.
  const Light m = point({1, 1e-3, 0}, {1, 0, 0});
  EXPECT_NEAR(lightContribution(m, m.position, {0, 0, 0}, kUp).r, 1e-3 / std::sqrt(1 + 1e-6), 1e-12);
}

TEST(Evaluator, LightBehindTheSurfaceContributesNothing) {
  const Light l = point({0, -1, 0}, {1, 0, 0});
  EXPECT_EQ(lightContribution(l, l.position, {0, 0, 0}, kUp), glm::dvec3(0));
  Scene s;
  s.ambient = {0.1, 0.2, 0.3};
  s.lights.push_back(l);
  EXPECT_EQ(irradiance(s, {l.position}, {0, 0, 0}, kUp), s.ambient);
}

TEST(Evaluator, SpotConeEdge) {
  Light l = point({0, 1, 0}, {1, 0, 0});
  l.type = LightType::spot;
  l.direction = {0, -1, 0};
  l.cutoff_deg = 45;
  l.exponent = 2;
  // Angle from the axis is atan(r/1); the edge is at r = 1.
  auto at = [&](double r) { return lightContribution(l, l.position, {r, 0, 0}, kUp).r; };
  const double inside = 0.999, outside = 1.001;
  const double c = 1 / std::sqrt(1 + inside * inside);  // cos of the angle = n.l here
  EXPECT_NEAR(at(inside), std::pow(c, 2) * c, 1e-12);
  EXPECT_EQ(at(outside), 0.0);
  EXPECT_NEAR(at(0), 1.0, 1e-15);
  // Exponent 0: a hard-edged cone of full strength.
  l.exponent = 0;
  EXPECT_NEAR(at(inside), c, 1e-12);
}

TEST(Evaluator, SumsLightsAndClampsOutput) {
  Scene s;
  s.ambient = {0.25, 0.25, 0.25};
  s.lights.push_back(point({0, 1, 0}, {1, 0, 0}, {0.5, 0.5, 0.5}));
  s.lights.push_back(point({0, 2, 0}, {0, 0, 1}, {4, 0, 0}));
  const glm::dvec3 e = irradiance(s, lightPositionsAt(s, 0), {0, 0, 0}, kUp);
  EXPECT_DOUBLE_EQ(e.r, 0.25 + 0.5 + 1.0);
  EXPECT_DOUBLE_EQ(e.g, 0.75);

  Material m;
  m.base_color = {0.8, 0.5, 1.0};
  s.materials.push_back(m);
  Surface surf;
  surf.quad = {{-1, 0, 1}, {2, 0, 0}, {0, 0, -2}};
  s.surfaces.push_back(surf);
  Ray r{{0, 5, 0}, {0, -1, 0}};
  CameraMatrices cm;  // identity view: no far clipping of this ray
  s.camera.position = r.origin;
  auto hit = intersectSurface(s, 0, r);
  ASSERT_TRUE(hit);
  const glm::dvec3 out = shade(s, lightPositionsAt(s, 0), *hit);
  EXPECT_DOUBLE_EQ(out.r, 1.0);  // 0.8 * 1.75 clamps
  EXPECT_DOUBLE_EQ(out.g, 0.5 * 0.75);
  EXPECT_EQ(toLevel(out.g), 96);  // round(0.375 * 255) = round(95.625)
}

TEST(Evaluator, BilinearRepeatSampling) {
  Image img(2, 1);
  img.at(0, 0)[0] = 0;
  img.at(1, 0)[0] = 255;
  // Texel centres at u = 0.25 and 0.75; halfway between is 0.5.
  EXPECT_DOUBLE_EQ(sampleTexture(img, {0.25, 0.5}).r, 0.0);
  EXPECT_DOUBLE_EQ(sampleTexture(img, {0.75, 0.5}).r, 1.0);
  EXPECT_DOUBLE_EQ(sampleTexture(img, {0.5, 0.5}).r, 0.5);
  // u = 0 is halfway between the last texel (wrapped) and the first.
  EXPECT_DOUBLE_EQ(sampleTexture(img, {0.0, 0.5}).r, 0.5);
  EXPECT_DOUBLE_EQ(sampleTexture(img, {1.25, 0.5}).r, 0.0);
  EXPECT_DOUBLE_EQ(sampleTexture(img, {-0.25, 0.5}).r, 1.0);
}

TEST(Evaluator, QuadIntersectionCoordinates) {
  Scene s;
  s.materials.emplace_back();
  Surface surf;
  surf.quad = {{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  surf.uv_scale = {4, 2};
  s.surfaces.push_back(surf);
  auto hit = intersectSurface(s, 0, Ray{{2.5, 3, 0}, {0, -1, 0}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->ab.x, 0.75, 1e-12);
  EXPECT_NEAR(hit->ab.y, 0.5, 1e-12);
  EXPECT_NEAR(hit->uv.x, 3.0, 1e-12);
  EXPECT_NEAR(hit->uv.y, 1.0, 1e-12);
  EXPECT_NEAR(hit->t, 3.0, 1e-12);
  EXPECT_NEAR(glm::distance(hit->n, glm::dvec3(0, 1, 0)), 0.0, 1e-12);
  EXPECT_FALSE(intersectSurface(s, 0, Ray{{6, 3, 0}, {0, -1, 0}}));
}

}  // namespace
