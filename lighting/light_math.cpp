#include "lighting/light_math.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lucent::render {

double d0For(const glm::dvec3& k, double h) { return attenuationAt(k, h); }

Mix mixFor(const glm::dvec3& k, double h) {
  const double d0 = d0For(k, h);
  return {k.x / d0, k.y * h / d0, k.z * h * h / d0};
}

double falloffShape(const Mix& m, double u) {
  const double s2 = 1.0 + u * u;
  const double s = std::sqrt(s2);
  return 1.0 / (s * (m.wc + m.wl * s + m.wq * s2));
}

double influenceRadius(const Light& light, double eps) {
  const double c = maxChannel(light.color);
  if (c <= 0) return 0;
  const glm::dvec3 k = light.attenuation;
  // Solve kc + kl d + kq d^2 = c / kNegligible for d >= 0.
  const double rhs = c / eps - k.x;
  if (rhs <= 0) return 0;
  if (k.z > 0) return (-k.y + std::sqrt(k.y * k.y + 4 * k.z * rhs)) / (2 * k.z);
  if (k.y > 0) return rhs / k.y;
  return std::numeric_limits<double>::infinity();
}

namespace {

// The root s >= 0 of s (a + b s + c s^2) = T (a, b, c >= 0, T > 0): the
// left side grows and is convex for s > 0, so Newton from any s where it is
// at least T comes down to the root without passing it (to rounding). Each
// term alone reaching T gives such a start. +infinity where none grows.
double cubicRoot(double a, double b, double c, double T) {
  double s = std::numeric_limits<double>::infinity();
  if (a > 0) s = std::min(s, T / a);
  if (b > 0) s = std::min(s, std::sqrt(T / b));
  if (c > 0) s = std::min(s, std::cbrt(T / c));
  if (!std::isfinite(s)) return s;
  for (int i = 0; i < 100; ++i) {
    const double f = s * (a + s * (b + s * c)) - T;
    const double next = s - f / (a + s * (2 * b + 3 * c * s));
    if (!(next < s)) break;  // at the root, to rounding
    s = next;
  }
  return s;
}

}  // namespace

double planeReach(const glm::dvec3& k, double c, double h, double eps) {
  if (!(c > 0) || !(h > 0) || !(eps > 0) || c <= eps * attenuationAt(k, h)) return 0;
  // c (h / d) / att(d) = eps  <=>  d att(d) = c h / eps.
  return std::max(cubicRoot(k.x, k.y, k.z, c * h / eps), h);
}

double cutoffU(const Mix& mix, double brightness, double eps) {
  if (brightness * falloffShape(mix, 0) <= eps) return 0;
  // With s = sqrt(1 + u^2), brightness g(u) = eps  <=>  s (wc + wl s + wq s^2) = brightness / eps
  // (planeReach's equation over h). Past 1e12 it counts as unbounded.
  const double s = cubicRoot(mix.wc, mix.wl, mix.wq, brightness / eps);
  return std::min(std::sqrt(std::max(s * s - 1.0, 0.0)), 1e12);
}

namespace {

double filterLevels(const Mix& mix, double U, int size, double needed_u, double b) {
  const double d = 2 * U / size;
  // The cells that straddle the saturated disc filter with its texels too.
  const double from = b > 1 ? std::max(0.0, cutoffU(mix, b, 1.0) - 2 * d) : 0.0;
  if (from >= needed_u) return 0;
  double lap = 0;
  constexpr int kSamples = 24;
  for (int i = 0; i <= kSamples; ++i) {
    const double u = from + (needed_u - from) * double(i * i) / (kSamples * kSamples);
    const double e = std::max(1e-3, 0.05 * std::max(u, d));
    const double g0 = falloffShape(mix, u), gp = falloffShape(mix, u + e), gm = falloffShape(mix, std::abs(u - e));
    const double g2 = (gp - 2 * g0 + gm) / (e * e);
    const double g1 = u > e ? (gp - gm) / (2 * e * u) : g2;  // g'/u; -> g'' at the peak
    lap = std::max(lap, std::abs(g2 + g1));
  }
  return 255.0 * b * lap * d * d / 16.0;
}

}  // namespace

double mapFilterLevels(const Mix& mix, double U, int size, double needed_u, const glm::dvec3& b, double dim) {
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    if (!(b[c] > 0) || (c > 0 && b[c] == b[c - 1])) continue;
    worst = std::max(worst, filterLevels(mix, U, size, needed_u, b[c]));
    // Over [dim b, b] the worst is where saturation stops hiding the
    // texels (b near 1), else at an end.
    const double lo = dim * b[c];
    if (lo < b[c])
      for (double x : {lo, std::clamp(1.0, lo, b[c]), std::clamp(2.0, lo, b[c]), std::clamp(4.0, lo, b[c])})
        worst = std::max(worst, filterLevels(mix, U, size, needed_u, x));
  }
  return worst;
}

namespace {
// The filtering model at the tightest class, which is within
// kMapExtentRatio of the fitted extent (maps end two texels inside their
// edge). It bounds the peak's worst texel cell, a few pixels that a 99.9th
// percentile rarely sees (the demo's orbiting light measures p99.9 2 where
// it says 11): it refuses only past kMapFilterPixelLevels.
bool filtersAt(const Mix& lattice, double a, double needed_u, const glm::dvec3& b, int size, double dim) {
  const double U = std::max(a * needed_u, 0.25) * kMapExtentRatio * size / (size - 4);
  return mapFilterLevels(lattice, U, size, a * needed_u, b, dim) <= kMapFilterPixelLevels;
}
}  // namespace

bool mapCanDraw(const Mix& mix, double needed_u, const glm::dvec3& b, int size, double max_u, double levels,
                int lattice_steps, double* fit_error, double dim) {
  return mapCanDrawAtEither(mix, needed_u, b, size, 0, max_u, levels, lattice_steps, fit_error, dim);
}

bool mapFiltersAt(const Mix& mix, double needed_u, const glm::dvec3& b, int size, int lattice_steps, double dim) {
  const Mix lattice = latticeMix(nearestLatticePoint(mix, lattice_steps), lattice_steps);
  return filtersAt(lattice, fitLattice(mix, lattice, needed_u).a, needed_u, b, size, dim);
}

bool mapCanDrawAtEither(const Mix& mix, double needed_u, const glm::dvec3& b, int size, int fine_size, double max_u,
                        double levels, int lattice_steps, double* fit_error, double dim, double* seen_error,
                        double seen_dim) {
  // The lattice's fit is the same at either size: found once.
  if (fit_error) *fit_error = 0;
  if (seen_error) *seen_error = 0;
  if (!(needed_u <= max_u)) return false;
  const Mix lattice = latticeMix(nearestLatticePoint(mix, lattice_steps), lattice_steps);
  const LatticeFit fit = fitLattice(mix, lattice, needed_u);
  if (fit_error) *fit_error = fit.error;
  if (seen_error) *seen_error = seenFitError(mix, lattice, fit, needed_u, b, seen_dim);
  if (!(255.0 * maxChannel(b) * fit.error <= levels)) return false;
  return filtersAt(lattice, fit.a, needed_u, b, size, dim) ||
         (fine_size > 0 && filtersAt(lattice, fit.a, needed_u, b, fine_size, dim));
}

namespace {
// fitLattice's samples of u over [0, u_max]: denser near the peak, where g
// is large and bends most.
constexpr int kFitSamples = SeenFitProfile::kSamples;
double fitSample(int k, double u_max) {
  const double x = double(k + 1) / kFitSamples;
  return std::max(u_max, 1.0) * x * x;
}
}  // namespace

LatticeFit fitLattice(const Mix& mix, const Mix& lattice, double u_max) {
  if (mix.wc == lattice.wc && mix.wl == lattice.wl && mix.wq == lattice.wq) return {};
  constexpr int kSamples = kFitSamples;
  std::array<double, kSamples> u{}, want{};
  for (int k = 0; k < kSamples; ++k) {
    u[k] = fitSample(k, u_max);
    want[k] = falloffShape(mix, u[k]);
  }
  const auto worst = [&](double a) {
    double e = 0;
    for (int k = 0; k < kSamples; ++k) e = std::max(e, std::abs(falloffShape(lattice, a * u[k]) - want[k]));
    return e;
  };
  // Golden section: the worst error is unimodal in a near 1 (lattice
  // points are 1/steps apart, so a stays within a few per cent of 1).
  constexpr double kPhi = 0.6180339887498949;
  double lo = 0.8, hi = 1.25;
  double a1 = hi - kPhi * (hi - lo), a2 = lo + kPhi * (hi - lo);
  double e1 = worst(a1), e2 = worst(a2);
  for (int i = 0; i < 14; ++i) {
    if (e1 < e2) {
      hi = a2, a2 = a1, e2 = e1;
      a1 = hi - kPhi * (hi - lo), e1 = worst(a1);
    } else {
      lo = a1, a1 = a2, e1 = e2;
      a2 = lo + kPhi * (hi - lo), e2 = worst(a2);
    }
  }
  const double a = 0.5 * (lo + hi), e = worst(a), plain = worst(1.0);
  return e < plain ? LatticeFit{a, e} : LatticeFit{1.0, plain};
}

double latticeFit(const Mix& mix, const Mix& lattice, double u_max) { return fitLattice(mix, lattice, u_max).a; }

SeenFitProfile seenFitProfile(const Mix& mix, const Mix& lattice, const LatticeFit& fit, double u_max,
                              const glm::dvec3& b, double dim) {
  SeenFitProfile out;
  out.u_top = std::max(u_max, 1.0);
  if (fit.error == 0) return out;
  // At fitLattice's samples: the difference, and the smaller of the two.
  // g falls with u, so past a sample where dim b_c min < 1 pixels show up
  // to the next sample's difference too: the sample before it counts as
  // shown.
  std::array<double, kFitSamples> diff{}, low{};
  for (int k = 0; k < kFitSamples; ++k) {
    const double u = fitSample(k, u_max), want = falloffShape(mix, u), got = falloffShape(lattice, fit.a * u);
    diff[k] = std::abs(got - want), low[k] = std::min(got, want);
  }
  for (int k = 0; k < kFitSamples; ++k)
    for (int c = 0; c < 3; ++c)
      if (b[c] > 0 && dim * b[c] * low[std::min(k + 1, kFitSamples - 1)] < 1) out.shown[k][c] = b[c] * diff[k];
  return out;
}

glm::dvec3 SeenFitProfile::within(double lo, double hi) const {
  // Between two samples the difference is taken as the larger of theirs.
  if (!(lo <= u_top)) return glm::dvec3(0);
  const auto at = [&](double u) { return kFitSamples * std::sqrt(std::max(u, 0.0) / u_top) - 1; };
  const int first = std::clamp(int(std::floor(at(lo))), 0, kFitSamples - 1);
  const int last = std::clamp(int(std::ceil(at(std::min(hi, u_top)))), 0, kFitSamples - 1);
  glm::dvec3 worst(0);
  for (int k = first; k <= last; ++k) worst = glm::max(worst, shown[size_t(k)]);
  return worst;
}

double seenFitError(const Mix& mix, const Mix& lattice, const LatticeFit& fit, double u_max, const glm::dvec3& b,
                    double dim) {
  const double top = maxChannel(b);
  // Never past white: every sample shows (the fit's own error).
  if (!(dim * top > 1) || fit.error == 0) return fit.error;
  const SeenFitProfile profile = seenFitProfile(mix, lattice, fit, u_max, b, dim);
  double seen = 0;
  for (const glm::dvec3& k : profile.shown) seen = std::max(seen, maxChannel(k));
  // Relative to the brightest channel's peak, as fit.error is.
  return seen / top;
}

LatticePoint nearestLatticePoint(const Mix& m, int steps) {
  LatticePoint best;
  double bestD = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; i + j <= steps; ++j) {
      const Mix p = latticeMix({i, j}, steps);
      const double d = (p.wc - m.wc) * (p.wc - m.wc) + (p.wl - m.wl) * (p.wl - m.wl) +
                       (p.wq - m.wq) * (p.wq - m.wq);
      if (d < bestD) {
        bestD = d;
        best = {i, j};
      }
    }
  return best;
}

Mix latticeMix(LatticePoint p, int steps) {
  return {double(p.i) / steps, double(p.j) / steps, double(steps - p.i - p.j) / steps};
}

int latticeIndex(LatticePoint p, int steps) {
  // Rows of decreasing length: row i holds steps - i + 1 points.
  int index = 0;
  for (int r = 0; r < p.i; ++r) index += steps - r + 1;
  return index + p.j;
}

}  // namespace lucent::render

namespace lucent::render {

std::vector<float> generateLightMap(const Mix& mix, double U, int n) {
  const int m = quadrantSide(n);
  std::vector<float> texels(static_cast<size_t>(m) * m, 0.f);
  const double step = 2 * U / n;  // texel spacing in u
  auto g = [&](double us, double ut) { return falloffShape(mix, std::sqrt(us * us + ut * ut)); };
  for (int y = m; y < n - 1; ++y) {
    const double ut = ((y + 0.5) / n - 0.5) * 2 * U;
    for (int x = m; x < n - 1; ++x) {
      const double us = ((x + 0.5) / n - 0.5) * 2 * U;
      // Bilinear filtering undershoots a peak by about step^2/8 * laplacian(g)
      // between texels; storing g - step^2/16 * laplacian(g) splits that error
      // evenly between texels and cell centres, halving the worst case.
      // Outside the disc of radius U the map is unlit too, so the footprint
      // is a disc, not the map's square (within a texel of the edge, 0).
      if (std::sqrt(us * us + ut * ut) > U - step) continue;
      const double c = g(us, ut);
      const double lap = g(us + step, ut) + g(us - step, ut) + g(us, ut + step) + g(us, ut - step) - 4 * c;
      texels[static_cast<size_t>(y - m) * m + (x - m)] = float(std::max(0.0, c - lap / 16.0));
    }
  }
  return texels;
}

}  // namespace lucent::render
