// Texgen emulation and light-map math against docs/architecture.md's formulas ("Light-map math").
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lighting/evaluator.hpp"
#include "lighting/light_math.hpp"
#include "lighting/texgen.hpp"
#include "support/quadrant.hpp"

namespace {

using namespace lucent::render;

Surface tiltedQuad() {
  Surface s;
  // Neither axis-aligned nor at the origin.
  s.quad.origin = {1.0, -0.5, 2.0};
  s.quad.u = glm::dvec3(3.0, 1.0, -0.5);
  s.quad.v = glm::cross(glm::dvec3(0.2, 1.0, 0.4), s.quad.u);
  return s;
}

TEST(LightMath, MixWeightsSumToOneAndShapeIsOneAtZero) {
  for (glm::dvec3 k : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1), glm::dvec3(0.3, 0.2, 0.5)})
    for (double h : {0.01, 0.5, 3.0, 100.0}) {
      const Mix m = mixFor(k, h);
      EXPECT_NEAR(m.wc + m.wl + m.wq, 1.0, 1e-12);
      EXPECT_NEAR(falloffShape(m, 0), 1.0, 1e-12);
    }
  // Inverse square: g(u) = (1 + u^2)^(-3/2) whatever h is.
  const Mix q = mixFor({0, 0, 1}, 7.0);
  EXPECT_EQ(q.wq, 1.0);
  for (double u : {0.0, 0.5, 2.0, 10.0}) EXPECT_NEAR(falloffShape(q, u), std::pow(1 + u * u, -1.5), 1e-15);
}

TEST(LightMath, ShapeTimesBrightnessIsTheDiffuseTerm) {
  // I(p) = c (h/d) / (kc + kl d + kq d^2) = (c / D0) g(r / h).
  Light l;
  l.attenuation = {0.4, 0.3, 0.2};
  l.color = {1, 1, 1};
  const double h = 1.7;
  l.position = {0, h, 0};
  for (double r : {0.0, 0.3, 1.0, 4.0}) {
    const glm::dvec3 p(r, 0, 0);
    const double want = lightContribution(l, l.position, p, {0, 1, 0}).r;
    const double got = falloffShape(mixFor(l.attenuation, h), r / h) / d0For(l.attenuation, h);
    EXPECT_NEAR(got, want, 1e-12) << r;
  }
}

TEST(LightMath, PlaneReachIsWhereTheLightOnThePlaneFallsBelowTheCutoff) {
  // c (h / d) / att(d): the contract's n.l / att(d) at distance d from a
  // light h over the plane. Past planeReach every point gets less than eps.
  const double eps = kNegligible;
  for (const glm::dvec3 k : {glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0.5), glm::dvec3(1, 0, 0), glm::dvec3(0, 2, 0),
                             glm::dvec3(0.2, 0.1, 0.3)})
    for (double h : {0.05, 0.5, 3.0}) {
      const double c = 1.5, d = planeReach(k, c, h, eps);
      const auto on_plane = [&](double r) { return c * (h / r) / attenuationAt(k, r); };
      ASSERT_GE(d, h) << k.x << " " << k.y << " " << k.z << " h " << h;
      EXPECT_NEAR(on_plane(d) / eps, 1.0, 1e-6) << k.x << " " << k.y << " " << k.z << " h " << h;
      for (double past : {1.001, 1.5, 10.0}) EXPECT_LT(on_plane(d * past), eps);
      Light l;
      l.color = {c, 0, 0};
      l.attenuation = k;
      EXPECT_LE(d, influenceRadius(l, eps) * (1 + 1e-12));  // never past the sphere's cut
    }
  // A low light's footprint is a small part of its sphere's cut.
  Light low;
  low.color = {1, 1, 1};
  low.attenuation = {1, 0, 0.5};
  EXPECT_LT(planeReach(low.attenuation, 1.0, 0.05, eps), 0.25 * influenceRadius(low, eps));
  // Its foot below eps: it reaches nothing.
  EXPECT_EQ(planeReach({1, 0, 1}, 0.5 * eps, 0.5, eps), 0.0);
}

TEST(LightMath, InfluenceRadiusAndCutoff) {
  Light l;
  l.attenuation = {0, 0, 1};
  l.color = {2, 1, 1};
  const double r = influenceRadius(l);
  EXPECT_NEAR(2.0 / (r * r), kNegligible, 1e-12);
  l.attenuation = {1, 0, 0};
  EXPECT_TRUE(std::isinf(influenceRadius(l)));
  l.attenuation = {0, 2, 0};
  EXPECT_NEAR(2.0 / (2 * influenceRadius(l)), kNegligible, 1e-12);
  const Mix m = mixFor({0, 0, 1}, 1.0);
  const double u = cutoffU(m, 0.8);
  EXPECT_NEAR(0.8 * falloffShape(m, u), kNegligible, 1e-9);
  EXPECT_EQ(cutoffU(m, kNegligible / 2), 0.0);
}

TEST(LightMath, LatticeIsDenseAndNearest) {
  const int steps = 8;
  EXPECT_EQ(latticeIndex({0, 0}, steps), 0);
  EXPECT_EQ(latticeIndex({steps, 0}, steps), (steps + 1) * (steps + 2) / 2 - 1);
  EXPECT_EQ(nearestLatticePoint({0, 0, 1}, steps), (LatticePoint{0, 0}));
  EXPECT_EQ(nearestLatticePoint({1, 0, 0}, steps), (LatticePoint{steps, 0}));
  EXPECT_EQ(nearestLatticePoint({0.26, 0.49, 0.25}, steps), (LatticePoint{2, 4}));
}

// Largest |g_lattice(a u) - g_mix(u)| over [0, u_max], sampled densely.
double fitError(const Mix& mix, const Mix& lattice, double a, double u_max) {
  double e = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double u = u_max * k / 4000.0;
    e = std::max(e, std::abs(falloffShape(lattice, a * u) - falloffShape(mix, u)));
  }
  return e;
}

TEST(LightMath, PastWhiteOnlyTheLeftOverThatPixelsShowCounts) {
  // Corpus seed 5006's brightest light over its floor: 23 times white at
  // its foot (green, albedo in), so where its map misses most, near the
  // foot, the framebuffer's clamp shows nothing of it.
  Surface floor;
  floor.quad = {{-3.265, 0, 3.265}, {6.53, 0, 0}, {0, 0, -6.53}};
  Light l;
  l.color = {1037.049, 1968.83, 1186.318};
  l.attenuation = {0.009953293, 2.675588, 19.49228};
  l.position = {1.790948, 1.424292, -0.173094};
  const glm::dvec3 albedo(0.8100461, 0.5015463, 0.6308972);
  const LightOnSurface p = placeLight(floor, surfaceFrame(floor.quad), l, l.position);
  const Mix lattice = latticeMix(nearestLatticePoint(p.mix, 16), 16);
  const LatticeFit fit = fitLattice(p.mix, lattice, p.needed_u);
  const glm::dvec3 b = p.brightness * albedo;
  ASSERT_GT(maxChannel(b), 20);
  ASSERT_GT(fit.error, 0);
  const double seen = seenFitError(p.mix, lattice, fit, p.needed_u, b, 1);
  EXPECT_LT(seen, 0.9 * fit.error);
  // Densely over the extent, in each channel, what a pixel of the light
  // alone can show: within what seen says.
  double shown = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double u = p.needed_u * k / 4000.0;
    const double got = falloffShape(lattice, fit.a * u), want = falloffShape(p.mix, u);
    for (int c = 0; c < 3; ++c) shown = std::max(shown, std::abs(std::min(b[c] * got, 1.0) - std::min(b[c] * want, 1.0)));
  }
  EXPECT_GT(shown, 0);
  EXPECT_LE(shown, maxChannel(b) * seen);
  // Within white, or on a texture (whose texels may dim it to 0: dim 0),
  // every sample shows: the fit's own error.
  EXPECT_EQ(seenFitError(p.mix, lattice, fit, p.needed_u, b / (2 * maxChannel(b)), 1), fit.error);
  EXPECT_EQ(seenFitError(p.mix, lattice, fit, p.needed_u, b, 0), fit.error);
  // Its profile's largest is seen, in b's units.
  const SeenFitProfile profile = seenFitProfile(p.mix, lattice, fit, p.needed_u, b, 1);
  double top = 0;
  for (const glm::dvec3& k : profile.shown) top = std::max(top, maxChannel(k));
  EXPECT_DOUBLE_EQ(top, maxChannel(b) * seen);
  EXPECT_EQ(profile.within(2 * profile.u_top, 3 * profile.u_top), glm::dvec3(0));
  EXPECT_EQ(maxChannel(profile.within(0, profile.u_top)), top);
}

TEST(LightMath, FilteringIsMeasuredPerChannel) {
  // Corpus seed 1000501: a constant-attenuation light 2.5 in red and 9 in
  // green and blue over a floor (albedo 0.34, 0.82, 0.98). Green and blue
  // saturate over the whole floor and hide their texels; red does not.
  const Mix c = mixFor({1, 0, 0}, 28.5);
  const glm::dvec3 b = glm::dvec3(2.55, 9.05, 8.96) * glm::dvec3(0.338, 0.816, 0.977);
  const double U = 16, needed_u = 2.07;  // a 32-texel map of class 16: a texel a sixth of the floor
  const double red = mapFilterLevels(c, U, 32, needed_u, glm::dvec3(b.r));
  EXPECT_GT(red, 10);  // far past LightMapCache::kFilterLevels (0.5)
  EXPECT_EQ(mapFilterLevels(c, U, 32, needed_u, glm::dvec3(b.b)), 0.0);  // what the brightest channel said
  EXPECT_EQ(mapFilterLevels(c, U, 32, needed_u, b), red);
}

TEST(LightMath, FilteringCountsASpotsLobeBelowSaturation) {
  // Corpus seed 1000510: a spot of c / D0 9750 over a floor. Its map is
  // saturated wherever its texels are read, but its lobe (cos^10.5 down
  // to the cone's edge at 49.5 degrees) takes it below 1 there.
  const Mix lin = mixFor({0, 0.23, 0}, 7.68);
  const glm::dvec3 b(2987, 6762, 7198);  // c / D0 times the floor's albedo
  const double dim = std::pow(std::cos(glm::radians(49.5)), 10.5);
  EXPECT_EQ(mapFilterLevels(lin, 16, 32, 5.7, b), 0.0);  // saturated: nothing shows
  EXPECT_GT(mapFilterLevels(lin, 16, 32, 5.7, b, dim), 5);  // far past LightMapCache::kFilterLevels (0.5)
}

TEST(LightMath, LatticeFitReadsTheMapAtAScaledU) {
  constexpr int kSteps = 16;
  // On a lattice point the map is the light's own: no scale.
  const Mix on = latticeMix({4, 3}, kSteps);
  EXPECT_EQ(latticeFit(on, on, 8.0), 1.0);
  // The demo's orbiting light over the floor: kc 0.3, kq 0.2 at h = 1.
  const Mix demo = mixFor({0.3, 0.0, 0.2}, 1.0);
  const Mix near = latticeMix(nearestLatticePoint(demo, kSteps), kSteps);
  const double a = latticeFit(demo, near, 10.0);
  EXPECT_GT(a, 1.0);  // the lattice's wider quadratic share narrows less
  EXPECT_LT(fitError(demo, near, a, 10.0), fitError(demo, near, 1.0, 10.0) / 3);
  // Across the simplex the fit never does worse than the plain map.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    double x = unit(rng), y = unit(rng);
    if (x > y) std::swap(x, y);
    const Mix mix{x, y - x, 1 - y};
    const Mix lat = latticeMix(nearestLatticePoint(mix, kSteps), kSteps);
    const double u_max = 1 + 9 * unit(rng);
    const double fit = latticeFit(mix, lat, u_max);
    EXPECT_LE(fitError(mix, lat, fit, u_max), fitError(mix, lat, 1.0, u_max) * 1.02 + 1e-5) << trial;
  }
}

TEST(LightMath, MapIsItsQuadrant) {
  const int n = 16;
  const Mix m = mixFor({0, 0.5, 1}, 1.0);
  const auto q = generateLightMap(m, 4.0, n);
  ASSERT_EQ(q.size(), std::size_t(n / 2 * n / 2));
  // Quadrant texel (i, j) is the full map's (n/2 + i, n/2 + j): g at its centre, prefiltered.
  const double U = 4.0, step = 2 * U / n;
  auto g = [&](double a, double b) { return falloffShape(m, std::sqrt(a * a + b * b)); };
  for (const auto& [i, j] : {std::pair{0, 0}, {1, 0}, {3, 2}, {2, 5}}) {
    const double us = ((n / 2 + i + 0.5) / n - 0.5) * 2 * U, ut = ((n / 2 + j + 0.5) / n - 0.5) * 2 * U;
    const double lap = g(us + step, ut) + g(us - step, ut) + g(us, ut + step) + g(us, ut - step) - 4 * g(us, ut);
    EXPECT_NEAR(q[std::size_t(j * (n / 2) + i)], g(us, ut) - lap / 16, 1e-6) << i << "," << j;
  }
}

TEST(LightMath, MapEdgesAreExactlyNoLight) {
  const int n = 16;
  const auto t = lucent::test::fullFromQuadrant(generateLightMap(mixFor({1, 0, 0}, 1.0), 4.0, n), n);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(t[i], 0.f);
    EXPECT_EQ(t[(n - 1) * n + i], 0.f);
    EXPECT_EQ(t[i * n], 0.f);
    EXPECT_EQ(t[i * n + n - 1], 0.f);
  }
}

// Bilinear reconstruction of a map at u (along s, t = the row through the
// centre), as GL_LINEAR does it with CLAMP_TO_EDGE.
double reconstruct(const std::vector<float>& t, int n, double U, double us, double ut) {
  const double x = (us / (2 * U) + 0.5) * n - 0.5, y = (ut / (2 * U) + 0.5) * n - 0.5;
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int i, int j) { return double(t[std::clamp(j, 0, n - 1) * n + std::clamp(i, 0, n - 1)]); };
  return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
         (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

TEST(LightMath, PrefilteredMapReconstructsThePeakBetter) {
  const int n = 64;
  const double U = 8;
  const Mix m = mixFor({0, 0, 1}, 1.0);
  const auto t = lucent::test::fullFromQuadrant(generateLightMap(m, U, n), n);
  // Texels hold g - step^2/16 * laplacian(g), the laplacian by differences.
  const double step = 2 * U / n;
  const int i = n / 2 + 1, j = n / 2 - 2;
  const double us = ((i + 0.5) / n - 0.5) * 2 * U, ut = ((j + 0.5) / n - 0.5) * 2 * U;
  auto g = [&](double a, double b) { return falloffShape(m, std::sqrt(a * a + b * b)); };
  const double lap = g(us + step, ut) + g(us - step, ut) + g(us, ut + step) + g(us, ut - step) - 4 * g(us, ut);
  EXPECT_NEAR(t[j * n + i], g(us, ut) - lap / 16, 1e-6);
  // Against plain samples of g, the worst reconstruction error near the peak halves or better.
  std::vector<float> plain(t.size(), 0.f);
  for (int y = 1; y < n - 1; ++y)
    for (int x = 1; x < n - 1; ++x)
      plain[y * n + x] = float(g(((x + 0.5) / n - 0.5) * 2 * U, ((y + 0.5) / n - 0.5) * 2 * U));
  double worstPre = 0, worstPlain = 0;
  for (double a = -2; a <= 2; a += 0.01)
    for (double b = -2; b <= 2; b += 0.05) {
      worstPre = std::max(worstPre, std::abs(reconstruct(t, n, U, a, b) - g(a, b)));
      worstPlain = std::max(worstPlain, std::abs(reconstruct(plain, n, U, a, b) - g(a, b)));
    }
  EXPECT_LT(worstPre, 0.6 * worstPlain) << worstPre << " vs " << worstPlain;
}

TEST(Texgen, FrameIsOrthonormalAndFollowsTheQuad) {
  const Surface s = tiltedQuad();
  const SurfaceFrame f = surfaceFrame(s.quad);
  EXPECT_NEAR(glm::length(f.n), 1, 1e-12);
  EXPECT_NEAR(glm::length(f.e_s), 1, 1e-12);
  EXPECT_NEAR(glm::length(f.e_t), 1, 1e-12);
  EXPECT_NEAR(glm::dot(f.n, f.e_s), 0, 1e-12);
  EXPECT_NEAR(glm::dot(f.n, f.e_t), 0, 1e-12);
  EXPECT_NEAR(glm::dot(f.e_s, f.e_t), 0, 1e-12);
  EXPECT_NEAR(glm::distance(f.n, quadNormal(s.quad)), 0, 1e-12);
}

TEST(Texgen, PlacementMatchesTheDefinitions) {
  const Surface s = tiltedQuad();
  const SurfaceFrame f = surfaceFrame(s.quad);
  Light l;
  l.attenuation = {0.5, 0.25, 1.0};
  l.color = {1, 0.5, 2};
  const glm::dvec3 L = s.quad.origin + 0.3 * s.quad.u + 0.6 * s.quad.v + 1.25 * f.n;
  const LightOnSurface p = placeLight(s, f, l, L);
  ASSERT_TRUE(p.lit);
  EXPECT_NEAR(p.h, 1.25, 1e-12);
  EXPECT_NEAR(glm::distance(p.q, L - 1.25 * f.n), 0, 1e-12);
  const double d0 = 0.5 + 0.25 * 1.25 + 1.0 * 1.25 * 1.25;
  EXPECT_NEAR(p.brightness.b, 2.0 / d0, 1e-12);
  // Behind the plane, or on it: no light.
  EXPECT_FALSE(placeLight(s, f, l, L - 2.5 * f.n).lit);
  EXPECT_FALSE(placeLight(s, f, l, L - 1.25 * f.n).lit);
}

TEST(Texgen, TextureCoordinatesAtSampledPoints) {
  const Surface s = tiltedQuad();
  const SurfaceFrame f = surfaceFrame(s.quad);
  Light l;
  l.attenuation = {0, 0, 1};
  const glm::dvec3 L = s.quad.origin + 0.5 * s.quad.u + 0.5 * s.quad.v + 0.8 * f.n;
  const LightOnSurface p = placeLight(s, f, l, L);
  const double U = 6.0;
  const TexgenMatrix tg = lightTexgen(f, p, U);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ab(0, 1);
  for (int i = 0; i < 100; ++i) {
    const glm::dvec3 x = s.quad.origin + ab(rng) * s.quad.u + ab(rng) * s.quad.v;
    const double sIn = glm::dot(x - p.q, f.e_s), tIn = glm::dot(x - p.q, f.e_t);
    const glm::dvec2 st = tg.apply(x);
    EXPECT_NEAR(st.x, sIn / (p.h * U), 1e-12);
    EXPECT_NEAR(st.y, tIn / (p.h * U), 1e-12);
    // The map's u at that texture coordinate is r / h.
    const double u = glm::length(st * U);
    EXPECT_NEAR(u, std::sqrt(sIn * sIn + tIn * tIn) / p.h, 1e-9);
  }
  // q maps to the map's centre; the footprint's edge, r = h U, to its border.
  EXPECT_NEAR(glm::length(tg.apply(p.q)), 0, 1e-12);
  const glm::dvec3 edge = p.q + footprintRadius(p.h, U) * f.e_s;
  EXPECT_NEAR(tg.apply(edge).x, 1.0, 1e-12);
  EXPECT_NEAR(footprintRadius(2.0, 3.0), 6.0, 0);
}

TEST(Texgen, FoldMatchesPlanesThenTextureMatrix) {
  const glm::dvec4 ps(0.3, -0.7, 0.2, 1.5), pt(-0.1, 0.4, 0.9, -0.25);
  glm::dmat4 tm(1.0);
  tm[0] = {0.8, 0.3, 0.0, 0.0};
  tm[1] = {-0.2, 1.1, 0.0, 0.0};
  tm[3] = {0.25, -0.5, 0.0, 1.0};
  const TexgenMatrix m = foldTexgen(ps, pt, tm);
  for (glm::dvec3 x : {glm::dvec3(0), glm::dvec3(1, 2, 3), glm::dvec3(-4, 0.5, 7)}) {
    const glm::dvec4 P(x, 1);
    const glm::dvec4 want = tm * glm::dvec4(glm::dot(ps, P), glm::dot(pt, P), 0, 1);
    const glm::dvec2 got = m.apply(x);
    EXPECT_NEAR(got.x, want.x, 1e-12);
    EXPECT_NEAR(got.y, want.y, 1e-12);
  }
}

}  // namespace

namespace {
// The planner checks a map at the light's extent rounded up (to 2^(1/8),
// lighting/planner.cpp mapCanDrawPair): that is only sound if a wider
// extent never passes where the light's own fails.
TEST(LightMath, AMapThatDrawsAWiderExtentDrawsTheNarrowerOne) {
  int accepted = 0, checked = 0;
  for (const glm::dvec3 k : {glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 600), glm::dvec3(1, 0, 0.5), glm::dvec3(0.2, 0.1, 0.3),
                             glm::dvec3(1, 0.3, 0)})
    for (double h : {0.05, 0.2, 1.0, 3.0})
      for (double c : {0.01, 0.3, 2.0, 40.0})
        for (double u = 0.5; u <= 256; u *= 1.37) {  // past max_u the planner checks the light's own
          const Mix mix = mixFor(k, h);
          const glm::dvec3 b(c / d0For(k, h));
          const double wide = std::min(std::exp2(std::ceil(8 * std::log2(u)) / 8), 256.0);
          for (double dim : {1.0, 0.3}) {
            double fit_wide = 0, fit_own = 0;
            const bool at_wide = mapCanDraw(mix, wide, b, 128, 256, 2.0, 16, &fit_wide, dim);
            const bool at_own = mapCanDraw(mix, u, b, 128, 256, 2.0, 16, &fit_own, dim);
            ++checked;
            accepted += at_wide;
            if (at_wide) {
              EXPECT_TRUE(at_own) << "k " << k.x << " " << k.y << " " << k.z << " h " << h << " c " << c << " u " << u;
              // The fit's samples move with the extent, so its left-over is
              // not strictly monotone in it; what the estimate takes of it
              // (255 b times the left-over, in levels) stays within a tenth
              // of a level of the light's own.
              EXPECT_LE(255.0 * maxChannel(b) * (fit_own - fit_wide), 0.1) << "u " << u;
            }
          }
        }
  EXPECT_GT(accepted, checked / 10);  // the sweep reaches both answers
  EXPECT_LT(accepted, checked);
}
}  // namespace
