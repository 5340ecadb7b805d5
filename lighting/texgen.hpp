#pragma once
// Emulated object-linear texgen (docs/architecture.md, "Light-map math"), pure math, no GL. For a
// planar surface and a light, the CPU folds the generating planes and the
// texture matrix into one 2x4 matrix; the vertex shader takes two dot
// products with the object-space position.
#include <glm/glm.hpp>

#include "lighting/light_math.hpp"
#include "model/scene.hpp"

namespace lucent::render {

// n = normalize(cross(u, v)), e_s = normalize(u), e_t = cross(n, e_s).
struct SurfaceFrame {
  glm::dvec3 origin{0};
  glm::dvec3 n{0, 0, 1}, e_s{1, 0, 0}, e_t{0, 1, 0};
  // Half the quad's longer diagonal: no point is nearer than this to all
  // four corners (the triangle inequality on a diagonal's ends).
  double half_diagonal = 0;
};
SurfaceFrame surfaceFrame(const Quad& q);

// Rows of the folded matrix: (s, t) = (dot(row_s, P), dot(row_t, P)), P = (x, y, z, 1).
struct TexgenMatrix {
  glm::dvec4 row_s{0};
  glm::dvec4 row_t{0};
  glm::dvec2 apply(const glm::dvec3& p) const {
    const glm::dvec4 P(p, 1);
    return {glm::dot(row_s, P), glm::dot(row_t, P)};
  }
};

// OpenGL's object-linear rule: s = dot(plane_s, P), t = dot(plane_t, P), then
// (s, t, 0, 1) through the texture matrix. Folded into one 2x4 matrix.
TexgenMatrix foldTexgen(const glm::dvec4& plane_s, const glm::dvec4& plane_t,
                        const glm::dmat4& texture_matrix);

// Below this h the light lies on the plane: it lights nothing (n.l = 0).
inline constexpr double kMinHeight = 1e-6;

struct LightOnSurface {
  bool lit = false;       // h > kMinHeight
  double h = 0;           // perpendicular distance dot(n, L - o)
  glm::dvec3 q{0};        // L projected onto the plane
  Mix mix;                // falloff mix at h
  glm::dvec3 brightness{0};  // c / D0 per channel
  double needed_u = 0;    // extent in u that matters on this surface
  // The least a spot's lobe leaves of it inside its cone, cos(cutoff)^n (1
  // for a point): where the map's brightness saturates, the lobe may not.
  double dim = 1;
  bool per_pixel = false;  // the renderer draws it per pixel instead of from a map
};

// The light's placement on the surface; needed_u is the smaller of where the
// light fades below `eps` and the farthest corner of the quad.
LightOnSurface placeLight(const Surface& surface, const SurfaceFrame& frame, const Light& light,
                          const glm::dvec3& light_pos, double eps = kNegligible);

// What a placement takes from the light's height alone (h > kMinHeight):
// the same for every surface in one plane, so the planner computes it once
// a light and plane (a tiled floor's thousand pieces ask it once).
struct LightAtHeight {
  double h = 0;
  Mix mix;
  glm::dvec3 brightness{0};  // c / D0 per channel
  double dim = 1;            // as LightOnSurface::dim
  double cut_u = 0;          // cutoffU(mix, max channel of brightness, eps)
};
LightAtHeight lightAtHeight(const Light& light, double h, double eps = kNegligible);
// placeLight's result from its height's part; the same values bit for bit.
LightOnSurface placeLight(const Surface& surface, const SurfaceFrame& frame, const LightAtHeight& at,
                          const glm::dvec3& light_pos);

// The texgen for a light placed on a surface and a map covering u in [-U, U]:
// a translation to q and a scale of 1/(h U), so (s, t) spans [-1, 1] over
// the map; the shaders read its stored quadrant at (|s|, |t|).
TexgenMatrix lightTexgen(const SurfaceFrame& frame, const LightOnSurface& placed, double U);

// Footprint radius in world units of a map covering [-U, U] at height h.
inline double footprintRadius(double h, double U) { return h * U; }

}  // namespace lucent::render
