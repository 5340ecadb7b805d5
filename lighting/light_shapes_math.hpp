#pragma once
// The light models besides the 2D maps, their math (docs/architecture.md,
// "Other light models"): spot cookies projected with texture2DProj, radial
// falloff tables (an N x 1 texture indexed by r^2 = |(p - L) / R|^2) and
// falloff volumes (indexed by (p - L) / (2R) + 0.5). Pure C++, no GL: the
// planner estimates with it, gl/light_shapes.hpp makes the textures from it.
#include <vector>

#include <glm/glm.hpp>

#include "lighting/light_math.hpp"
#include "model/scene.hpp"

namespace lucent::render {

// The sizes shapes are made at by default, chosen by measurement (bench's
// cookie_size, table_size and volume_size rows, docs/bench_light_models.csv).
inline constexpr int kDefaultCookieSize = 64, kDefaultTableSize = 1024, kDefaultVolumeSize = 16;

// Spots wider than this are not projected (tan grows without bound toward
// 90 degrees, and the cookie's texels with it): they stay per pixel.
inline constexpr double kMaxCookieCutoffDeg = 80;
bool projectable(const Light& light);


// Projective texgen for a spot at L: (s, t, r, q) = M (x, y, z, 1), M =
// bias-and-scale x projection x the light's view. q is the distance along
// the spot's axis (q <= 0: behind the light, unlit); (s/q, t/q) is the
// cookie coordinate, the cone's edge at cookieEdge from its centre.
glm::dmat4 spotProjector(const Light& light, const glm::dvec3& position, int cookie_size);
// The cone's edge in every cookie: at this distance from the centre, in
// texture coordinates, two texels inside the border, so that bilinear
// filtering anywhere inside the cone reads no texel of the zero ring.
inline double cookieEdge(int size) { return 0.5 - 2.0 / size; }
// The cookie's quadrant (size/2 x size/2 texels, row-major, t rows of s;
// the size x size cookie is symmetric in both axes and the shaders read it
// at |s - 1/2|, |t - 1/2|, as lighting/light_math.hpp's maps):
// max(0, cos)^exponent at each texel's direction, 0 on the outermost ring.
// The function goes on past the cone's edge (to the ring), so filtering
// inside the cone never mixes in the dark outside: the shaders cut the cone
// exactly at cookieEdge on the projected coordinate, per fragment, where a
// texel grid would blur a hard-edged spot's step over a texel (measured: 72
// levels on walls.json).
std::vector<float> generateCookie(double exponent, double cutoff_deg, int size);
// Whether the spot's cone at L meets the sphere (centre, radius), or the
// quad (exactly: a corner inside, the axis through it, or an edge across
// the cone's surface).
bool coneMeetsSphere(const Light& light, const glm::dvec3& position, const glm::dvec3& centre, double radius);
bool coneMeetsQuad(const Light& light, const glm::dvec3& position, const Quad& quad);

// Radial falloff for a light of attenuation k and reach R: texel j of N
// holds min(1, A / att(R sqrt(x_j))) at x_j = (j + 0.5) / N, and 0 in the
// last texel (r >= 1 is past the reach). A = kc, or att at the first texel
// when kc is 0; a pass multiplies by colour / A.
double radialScale(const glm::dvec3& attenuation, double R, int size);
// The R a table or volume is made for: the reach rounded up to a step of
// 2^(1/8), so a light whose colour (and so reach) is animated reuses a few
// tables instead of making one a frame.
double radialExtent(double reach);
// A volume's R for a light whose table spans R: wider by three voxels, so
// the points within R stay clear of the zero shell and the voxels next to it.
inline double volumeExtent(double R, int size) { return R * size / (size - 3.0); }
std::vector<float> generateRadialTable(const glm::dvec3& attenuation, double R, int size);
// size^3 voxels (x fastest): the same function of |v|, v = 2 (i + 0.5) / size
// - 1 per axis, 0 on the outermost shell and for |v| >= 1.
std::vector<float> generateFalloffVolume(const glm::dvec3& attenuation, double R, int size);
// Largest |what the table gives - 1 / att(d)| for d in [d_lo, d_hi] (within
// R), per unit of colour: the planner's estimate of a radial pass's error.
double radialTableError(const glm::dvec3& attenuation, double R, int size, double d_lo, double d_hi);
// The same for a volume's trilinear filtering, along a few directions.
double volumeError(const glm::dvec3& attenuation, double R, int size, double d_lo, double d_hi);

}  // namespace lucent::render
