#include "lighting/texgen.hpp"

#include <algorithm>
#include <cmath>

namespace lucent::render {

SurfaceFrame surfaceFrame(const Quad& q) {
  SurfaceFrame f;
  f.origin = q.origin;
  f.n = glm::normalize(glm::cross(q.u, q.v));
  f.e_s = glm::normalize(q.u);
  f.e_t = glm::cross(f.n, f.e_s);
  f.half_diagonal = 0.5 * std::max(glm::length(q.u + q.v), glm::length(q.u - q.v));
  return f;
}

TexgenMatrix foldTexgen(const glm::dvec4& plane_s, const glm::dvec4& plane_t,
                        const glm::dmat4& tm) {
  // (s, t, 0, 1) -> tm * (s, t, 0, 1); rows 0 and 1 of the result as
  // functions of P: row_k = tm[0][k] * plane_s + tm[1][k] * plane_t + tm[3][k] * (0,0,0,1).
  TexgenMatrix m;
  m.row_s = tm[0][0] * plane_s + tm[1][0] * plane_t + glm::dvec4(0, 0, 0, tm[3][0]);
  m.row_t = tm[0][1] * plane_s + tm[1][1] * plane_t + glm::dvec4(0, 0, 0, tm[3][1]);
  return m;
}

LightAtHeight lightAtHeight(const Light& light, double h, double eps) {
  LightAtHeight a;
  a.h = h;
  a.mix = mixFor(light.attenuation, h);
  a.brightness = light.color / d0For(light.attenuation, h);
  if (light.type == LightType::spot)
    a.dim = std::pow(std::max(std::cos(glm::radians(light.cutoff_deg)), 0.0), light.exponent);
  a.cut_u = cutoffU(a.mix, maxChannel(a.brightness), eps);
  return a;
}

LightOnSurface placeLight(const Surface& surface, const SurfaceFrame& frame, const LightAtHeight& at,
                          const glm::dvec3& L) {
  LightOnSurface p;
  p.h = at.h;
  if (!(p.h > kMinHeight) || !std::isfinite(p.h)) return p;
  p.lit = true;
  p.q = L - p.h * frame.n;
  p.mix = at.mix;
  p.brightness = at.brightness;
  p.dim = at.dim;
  // The farthest corner is at least half_diagonal away: where that is
  // past the cut by a margin for rounding, the cut decides, bit for bit,
  // with no corner's distance (a light over a large floor).
  if (frame.half_diagonal > at.cut_u * p.h * (1 + 1e-9)) {
    p.needed_u = at.cut_u;
    return p;
  }
  const Quad& q = surface.quad;
  // One square root: sqrt is monotone and correctly rounded, so this is
  // the largest of the corners' lengths bit for bit.
  double farthest2 = 0;
  for (const glm::dvec3& corner : {q.origin, q.origin + q.u, q.origin + q.v, q.origin + q.u + q.v}) {
    const glm::dvec3 to = corner - p.q;
    farthest2 = std::max(farthest2, glm::dot(to, to));
  }
  p.needed_u = std::min(at.cut_u, std::sqrt(farthest2) / p.h);
  return p;
}

LightOnSurface placeLight(const Surface& surface, const SurfaceFrame& frame, const Light& light,
                          const glm::dvec3& L, double eps) {
  const double h = glm::dot(frame.n, L - frame.origin);
  if (!(h > kMinHeight) || !std::isfinite(h)) {
    LightOnSurface p;
    p.h = h;
    return p;
  }
  return placeLight(surface, frame, lightAtHeight(light, h, eps), L);
}

TexgenMatrix lightTexgen(const SurfaceFrame& f, const LightOnSurface& placed, double U) {
  const double k = 1.0 / (placed.h * U);
  // Generating planes: in-plane coordinates relative to q.
  const glm::dvec4 plane_s(f.e_s, -glm::dot(f.e_s, placed.q));
  const glm::dvec4 plane_t(f.e_t, -glm::dot(f.e_t, placed.q));
  glm::dmat4 tm(1.0);
  tm[0][0] = k;
  tm[1][1] = k;
  return foldTexgen(plane_s, plane_t, tm);
}

}  // namespace lucent::render
