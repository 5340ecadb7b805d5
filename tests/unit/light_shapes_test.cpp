// Spot cookies, projective texgen, radial tables and falloff volumes
// (render/light_shapes) against their definitions, without GL.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "lighting/light_shapes_math.hpp"
#include "lighting/planner.hpp"
#include "support/quadrant.hpp"

namespace {

using namespace lucent::render;

Light spot(glm::dvec3 dir, double cutoff, double exponent) {
  Light l;
  l.type = LightType::spot;
  l.direction = glm::normalize(dir);
  l.cutoff_deg = cutoff;
  l.exponent = exponent;
  return l;
}

TEST(Projector, AgreesWithOpenGlsBiasScaleProjectionView) {
  // OpenGL's projective texturing: T = bias * scale * perspective * lookAt
  // from the light along its direction, fov twice the angle whose tangent
  // puts the cone's edge at cookieEdge. (s, t, q) must match up to the
  // rotation about the axis that lookAt's up vector picks: q exactly, and
  // the projected distance from the cookie's centre exactly.
  const int size = 64;
  const Light l = spot({0.3, -1, 0.2}, 35, 10);
  const glm::dvec3 L(1, 4, -2);
  const glm::dmat4 M = spotProjector(l, L, size);
  const double tan_half = std::tan(glm::radians(35.0)) * 0.5 / cookieEdge(size);
  const glm::dmat4 proj = glm::perspective(2 * std::atan(tan_half), 1.0, 0.1, 100.0);
  const glm::dmat4 view = glm::lookAt(L, L + l.direction, glm::dvec3(1, 0, 0));
  const glm::dmat4 bias = glm::translate(glm::dmat4(1), glm::dvec3(0.5)) * glm::scale(glm::dmat4(1), glm::dvec3(0.5));
  const glm::dmat4 T = bias * proj * view;
  for (const glm::dvec3 p : {glm::dvec3(1.5, 0, -1.5), glm::dvec3(2.5, 0.5, -0.7), glm::dvec3(-1, 1, -3),
                             glm::dvec3(1.2, 3, -1.9)}) {
    const glm::dvec4 ours = M * glm::dvec4(p, 1), gl = T * glm::dvec4(p, 1);
    EXPECT_NEAR(ours.w, gl.w, 1e-9);  // q: the distance along the axis
    const glm::dvec2 a = glm::dvec2(ours) / ours.w - 0.5, b = glm::dvec2(gl) / gl.w - 0.5;
    EXPECT_NEAR(glm::length(a), glm::length(b), 1e-9);
  }
  // Known projections: on the axis at distance 2, the cookie's centre;
  // along the cone's edge, at cookieEdge; behind the light, q < 0.
  const glm::dvec4 axis = M * glm::dvec4(L + 2.0 * l.direction, 1);
  EXPECT_NEAR(axis.w, 2, 1e-12);
  EXPECT_NEAR(axis.x / axis.w, 0.5, 1e-12);
  EXPECT_NEAR(axis.y / axis.w, 0.5, 1e-12);
  const glm::dvec3 side = glm::normalize(glm::cross(l.direction, glm::dvec3(0, 0, 1)));
  const glm::dvec3 edge = glm::normalize(l.direction * std::cos(glm::radians(35.0)) + side * std::sin(glm::radians(35.0)));
  const glm::dvec4 e = M * glm::dvec4(L + 3.0 * edge, 1);
  EXPECT_NEAR(glm::length(glm::dvec2(e) / e.w - 0.5), cookieEdge(size), 1e-9);
  EXPECT_LT((M * glm::dvec4(L - 1.0 * l.direction, 1)).w, 0);
}

TEST(Cookie, HoldsTheSpotTermWithAZeroRing) {
  const int n = 64;
  const std::vector<float> quadrant = generateCookie(8, 30, n);
  ASSERT_EQ(quadrant.size(), std::size_t(n / 2 * n / 2));
  const std::vector<float> c = lucent::test::fullFromQuadrant(quadrant, n);
  for (int i = 0; i < n; ++i)
    for (int ring : {0, n - 1}) {
      EXPECT_EQ(c[std::size_t(ring * n + i)], 0.f);
      EXPECT_EQ(c[std::size_t(i * n + ring)], 0.f);
    }
  // Texel (i, j) looks along a known angle: cos^8 of it.
  const double k = cookieEdge(n) / std::tan(glm::radians(30.0));
  for (const auto& [i, j] : {std::pair{32, 32}, {40, 30}, {50, 12}, {58, 33}}) {
    const double s = ((i + 0.5) / n - 0.5) / k, t = ((j + 0.5) / n - 0.5) / k;
    const double cosa = 1 / std::sqrt(1 + s * s + t * t);
    EXPECT_NEAR(c[std::size_t(j * n + i)], std::pow(cosa, 8), 1e-6);
  }
  // Exponent 0: 1 everywhere inside the ring (the cone is cut in the shader).
  for (float v : generateCookie(0, 45, 16)) EXPECT_TRUE(v == 0.f || v == 1.f);
}

TEST(Cone, MeetsQuadsAndSpheresExactlyWhereItShould) {
  const Light down = spot({0, -1, 0}, 30, 1);
  const glm::dvec3 L(0, 2, 0);
  Quad floor{{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  EXPECT_TRUE(coneMeetsQuad(down, L, floor));  // the axis hits it
  // A floor tile beside the cone's footprint (radius 2 tan 30 = 1.15).
  Quad beside{{1.3, 0, 1}, {1, 0, 0}, {0, 0, -2}};
  EXPECT_FALSE(coneMeetsQuad(down, L, beside));
  Quad touching{{1.0, 0, 1}, {1, 0, 0}, {0, 0, -2}};  // an edge crosses it, no corner inside
  EXPECT_TRUE(coneMeetsQuad(down, L, touching));
  // The ceiling above the light is behind it: the mirrored cone is not the cone.
  Quad ceiling{{-5, 4, -5}, {10, 0, 0}, {0, 0, 10}};
  EXPECT_FALSE(coneMeetsQuad(down, L, ceiling));
  EXPECT_FALSE(coneMeetsSphere(down, L, {0, 5, 0}, 1));
  EXPECT_TRUE(coneMeetsSphere(down, L, {0, -3, 0}, 0.1));
  EXPECT_TRUE(coneMeetsSphere(down, L, {2.5, 0, 0}, 1.2));  // 51 degrees off, 25 wide
  EXPECT_FALSE(coneMeetsSphere(down, L, {2.5, 0, 0}, 0.5));
}

TEST(RadialTable, HoldsTheFalloffIndexedByRSquared) {
  const glm::dvec3 k(0.5, 0.2, 0.3);
  const double R = 6;
  const int n = 256;
  const std::vector<float> t = generateRadialTable(k, R, n);
  ASSERT_EQ(t.size(), std::size_t(n));
  EXPECT_EQ(t.back(), 0.f);  // r >= 1: past the reach, unlit
  const double A = radialScale(k, R, n);
  EXPECT_EQ(A, 0.5);  // kc
  for (int j : {0, 10, 100, 254}) {
    const double d = R * std::sqrt((j + 0.5) / n);
    EXPECT_NEAR(t[std::size_t(j)] / A, 1 / (k.x + k.y * d + k.z * d * d), 1e-6);
  }
  // kc = 0: scaled at the first texel, clamped to 1 inside it.
  const glm::dvec3 q(0, 0, 1);
  const std::vector<float> tq = generateRadialTable(q, R, n);
  EXPECT_FLOAT_EQ(tq[0], 1.f);
  EXPECT_LT(tq[1], 1.f);
  // Finer tables miss less (the planner's estimate of what a pass misses).
  const double coarse = radialTableError(k, R, 64, 0.5, 6), fine = radialTableError(k, R, 1024, 0.5, 6);
  EXPECT_GT(coarse, 4 * fine);
  EXPECT_LT(fine, 1e-3);
}

TEST(FalloffVolume, IsTheSameFunctionOfTheDistanceWithAZeroShell) {
  const glm::dvec3 k(1, 0, 0.5);
  const double R = 4;
  const int n = 16;
  const std::vector<float> v = generateFalloffVolume(k, R, n);
  ASSERT_EQ(v.size(), std::size_t(n * n * n));
  const auto at = [&](int x, int y, int z) { return v[(std::size_t(z) * n + y) * n + x]; };
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(at(0, i, 7), 0.f);
    EXPECT_EQ(at(i, n - 1, 3), 0.f);
    EXPECT_EQ(at(5, 9, 0), 0.f);
  }
  const auto c = [&](int i) { return 2.0 * (i + 0.5) / n - 1.0; };
  for (const auto& [x, y, z] : {std::tuple{8, 8, 8}, {5, 9, 7}, {2, 8, 8}}) {
    const double d = R * std::sqrt(c(x) * c(x) + c(y) * c(y) + c(z) * c(z));
    EXPECT_NEAR(at(x, y, z), 1 / (1 + 0.5 * d * d), 1e-6);  // A = kc = 1
  }
  EXPECT_GT(volumeError(k, R, 8, 0.5, 3.5), volumeError(k, R, 32, 0.5, 3.5));
  EXPECT_NEAR(volumeExtent(10, 16), 10 * 16 / 13.0, 1e-12);
  // Reaches are rounded up to steps of 2^(1/8).
  EXPECT_GE(radialExtent(5.3), 5.3);
  EXPECT_LT(radialExtent(5.3), 5.3 * 1.0906);
  EXPECT_EQ(radialExtent(5.3), radialExtent(5.31));
}

TEST(Packing, SpotsTakeTwoSlotsAndAtMostThreeAPass) {
  EXPECT_EQ(packedPasses(0, 0, 7), 0);
  EXPECT_EQ(packedPasses(0, 7, 7), 1);
  EXPECT_EQ(packedPasses(3, 1, 7), 1);
  EXPECT_EQ(packedPasses(3, 2, 7), 2);
  EXPECT_EQ(packedPasses(4, 0, 7), 2);  // 3 spots a pass at most
  EXPECT_EQ(packedPasses(3, 0, 6), 1);
  EXPECT_EQ(packedPasses(1, 5, 6), 2);
  EXPECT_GT(packedPasses(1, 0, 1), 1000);  // no room for a spot: never planned so
}

}  // namespace
