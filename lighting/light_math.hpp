#pragma once
// Light-map math (docs/architecture.md), pure C++ over GLM (no GL): falloff
// mixes on the simplex, the shape g(u), influence radii and map extents.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "model/scene.hpp"

namespace lucent::render {

// Half an 8-bit level: below this a contribution cannot change a pixel.
inline constexpr double kNegligible = 0.5 / 255.0;

// The falloff mix (w_c, w_l, w_q) of a light at perpendicular distance h,
// and D0 = kc + kl h + kq h^2. The weights sum to 1.
struct Mix {
  double wc = 0, wl = 0, wq = 1;
};
Mix mixFor(const glm::dvec3& attenuation, double h);
double d0For(const glm::dvec3& attenuation, double h);

// g(u) = (1+u^2)^(-1/2) / (w_c + w_l sqrt(1+u^2) + w_q (1+u^2)); g(0) = 1.
double falloffShape(const Mix& mix, double u);

// Where the light's largest possible contribution, max(color) / attenuation
// with n.l = 1, falls below `eps`; +infinity for kl = kq = 0.
double influenceRadius(const Light& light, double eps = kNegligible);

// Where a light of largest channel c at height h over a plane falls below
// `eps` on that plane: the distance d >= h where c (h / d) / att(d) = eps
// (the cosine n.l = h / d counted, unlike influenceRadius). Past it every
// point of the plane gets less than eps, so a pass may be clipped there; a
// low light's lit footprint is far smaller than its influence sphere's cut
// (docs/planner.md, "Footprints"). 0 where even its foot gets at most eps.
double planeReach(const glm::dvec3& attenuation, double c, double h, double eps);

// The smallest u past which (brightness * g(u)) stays below `eps`.
double cutoffU(const Mix& mix, double brightness, double eps = kNegligible);

// The cut-off per light when n lights may overlap. Dividing half a level by
// n bounds what all of them leave out, but widens every map's extent (and
// so its texels) by n^(1/3) for inverse-square lights; measured on 32
// overlapping lights, half a level / cbrt(n) keeps both the dropped tails
// and the peak's filtering error within the accuracy goals.
inline double negligibleFor(std::size_t lights) {
  return kNegligible / std::cbrt(static_cast<double>(lights > 1 ? lights : 1));
}

// What bilinear filtering of a map of `size` texels over [-U, U] (texels
// prefiltered as generateLightMap does) leaves, in 8-bit levels at albedo 1,
// on a light of brightness b = c / D0 read at u up to needed_u: about
// 255 b |laplacian g| d^2 / 16 for spacing d, where the light is not
// saturated (b g < 1) and in the cells that straddle that edge.
// b is per channel (c / D0 times the surface's albedo in each): a channel
// saturates on its own, and one that does not is not hidden by one that
// does (corpus seed 1000501: a light 2.5 in red and 9 in green and blue
// read a map whose one texel spanned the floor, its red peak 10% dark).
// dim (in (0, 1]) widens each channel's b to [dim b, b]: a spot's lobe
// takes a saturated map down to where its texels show (seed 1000510: a
// spot of c / D0 9750, the map judged saturated over the floor, 32 texels
// a side; multi p99.9 191 at the cone's edge).
double mapFilterLevels(const Mix& mix, double U, int size, double needed_u, const glm::dvec3& b, double dim = 1);

// Whether a light map of `size` texels with extent at most max_u can draw a
// (surface, light) use: its needed extent fits (else its tail past max_u
// would be cut, as a constant-attenuation light's is), and the lattice's map
// for the mix (`lattice_steps`, read at its fitted scale) matches the
// light's own falloff within `levels`. Near a corner of the simplex a small
// weight decides the tail: a light 0.13 above a wall with kc = 0.12,
// kq = 0.15 is 97% constant at its foot yet quadratic 3 m away, where the
// nearest lattice point (pure constant) is 12 times too bright; and the
// map's filtering model (mapFilterLevels) at the tightest extent class is
// within kMapFilterPixelLevels.
inline constexpr double kMapExtentRatio = 1.4142135623730951;
// A light whose lattice map misses its falloff by more than this (levels,
// at its surface's albedo) is drawn per pixel instead, by every light-map
// method: with the level any difference may round, within the bound of 3
// (docs/accuracy.md). At 6, lights the lattice fits 4 to 6 levels off were
// most of the sweep's accumulate and multi scenes over it (19 and 26 of
// 1000; 2 and 6 at 2). auto takes its --error-target less one where larger.
inline constexpr double kMapPixelLevels = 2.0;
// And one whose map's filtering model (mapFilterLevels) says more than this.
inline constexpr double kMapFilterPixelLevels = 16.0;
// And one whose colour (c / D0, its brightest channel) passes this: the
// light-map shaders take it as a mediump uniform, whose range GLES2
// guarantees only to 2^14. Past 65504 a driver that computes mediump in
// half floats makes it infinite, and infinity times a spot's zero outside
// its cone is NaN: black (the corpus' seed 103, a spot of c / D0 = 4e5:
// max 255 under multi).
inline constexpr double kMaxMapColor = 16384.0;
// fit_error, where given, gets the lattice map's left-over over the use's
// extent (in g, whose peak is 1).
bool mapCanDraw(const Mix& mix, double needed_u, const glm::dvec3& brightness, int size, double max_u, double levels,
                int lattice_steps, double* fit_error = nullptr, double dim = 1);
// mapCanDraw's filtering test alone: whether a map of `size` texels at the
// use's tightest extent class filters it within kMapFilterPixelLevels.
bool mapFiltersAt(const Mix& mix, double needed_u, const glm::dvec3& brightness, int size, int lattice_steps,
                  double dim = 1);
// mapCanDraw at the light-map cache's size, or else at its finer tier's
// (fine_size 0: none), whose maps serve only the uses the size does not
// filter (docs/map_sizes.md, "The finer tier").
// seen_error, where given, gets the part of fit_error that pixels can show
// (seenFitError) where the light dims to no less than seen_dim of its
// brightness on the surface.
bool mapCanDrawAtEither(const Mix& mix, double needed_u, const glm::dvec3& brightness, int size, int fine_size,
                        double max_u, double levels, int lattice_steps, double* fit_error = nullptr, double dim = 1,
                        double* seen_error = nullptr, double seen_dim = 1);

// Canonical mixes: the lattice (i, j, steps-i-j)/steps on the simplex.
struct LatticePoint {
  int i = 0, j = 0;  // w_c = i/steps, w_l = j/steps
  bool operator==(const LatticePoint&) const = default;
};
LatticePoint nearestLatticePoint(const Mix& mix, int steps);
// A light drawn with its lattice point's map reads it at a u: the scale a
// for which g_lattice(a u) fits the light's own g(u) over [0, u_max] with
// the least largest error (1 when no scale beats the plain map). The map's
// extent and the texgen's scale both take it in. Over 300 random mixes on
// the 16-step lattice the median largest error fell 6x, the worst 2x; the
// demo's p99.9 against the reference went from 4-5 levels to 2.
double latticeFit(const Mix& mix, const Mix& lattice, double u_max);
// The scale and the largest error left, relative to the peak g(0) = 1.
struct LatticeFit {
  double a = 1, error = 0;
};
LatticeFit fitLattice(const Mix& mix, const Mix& lattice, double u_max);
// The part of a fit's error that pixels can show, relative to the peak as
// fit.error is, for a light of peak brightness b (per channel, times the
// surface's albedo) dimmed to no less than dim b: where both g and the
// lattice's map pass white (dim b_c min(g, g_lattice) >= 1) the
// framebuffer's clamp shows neither, and a clamp moves a sum of lights no
// more than it moves each (docs/accuracy.md, "The estimate"). fit.error
// itself wherever dim b stays within white.
double seenFitError(const Mix& mix, const Mix& lattice, const LatticeFit& fit, double u_max, const glm::dvec3& b,
                    double dim);
// What seenFitError takes its largest of: at each of fitLattice's samples
// of u, per channel, b_c times the difference that pixels can show (0
// where white hides it). The planner sums lights' profiles where they fall
// on a surface (docs/accuracy.md, "The estimate").
struct SeenFitProfile {
  static constexpr int kSamples = 16;  // fitLattice's
  double u_top = 1;                    // the last sample's u
  std::array<glm::dvec3, kSamples> shown{};
  // The most each channel shows for u in [lo, hi] (0 past the last sample).
  glm::dvec3 within(double lo, double hi) const;
};
SeenFitProfile seenFitProfile(const Mix& mix, const Mix& lattice, const LatticeFit& fit, double u_max,
                              const glm::dvec3& b, double dim);
Mix latticeMix(LatticePoint p, int steps);
int latticeIndex(LatticePoint p, int steps);  // dense index, 0..(steps+1)(steps+2)/2-1

}  // namespace lucent::render

namespace lucent::render {

// The N x N map of g over u in [-U, U]^2 (texel centres) is symmetric in
// both axes, so what is stored is its quadrant u in [0, U]^2: N/2 x N/2
// texels, row-major, texels N/2.. of the full map's rows and columns. The
// shaders read it at |s|, |t| (docs/map_sizes.md, "Quadrants"): with
// CLAMP_TO_EDGE that filters exactly as the full map does (its two centre
// texels are equal), at a quarter of the memory. The outermost texels and
// every texel past radius U - 2U/N are exactly 0, the "no light" value, so
// everything outside the disc of radius U (the footprint) is unlit.
std::vector<float> generateLightMap(const Mix& mix, double U, int size);
// Texels a side of the stored quadrant of a size x size map or cookie.
inline int quadrantSide(int size) { return size / 2; }

}  // namespace lucent::render
