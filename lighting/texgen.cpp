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

LightOnSurface placeLight(const Surface& surface, const SurfaceFrame& frame, const Light& light,
                          const glm::dvec3& L, double eps) {
  LightOnSurface p;
  p.h = glm::dot(frame.n, L - frame.origin);
  if (!(p.h > kMinHeight) || !std::isfinite(p.h)) return p;
  p.lit = true;
  p.q = L - p.h * frame.n;
  p.mix = mixFor(light.attenuation, p.h);
  p.brightness = light.color / d0For(light.attenuation, p.h);
  if (light.type == LightType::spot)
    p.dim = std::pow(std::max(std::cos(glm::radians(light.cutoff_deg)), 0.0), light.exponent);
  const double c = maxChannel(p.brightness);
  const Quad& q = surface.quad;
  double farthest = 0;
  for (const glm::dvec3& corner : {q.origin, q.origin + q.u, q.origin + q.v, q.origin + q.u + q.v})
    farthest = std::max(farthest, glm::length(corner - p.q));
  p.needed_u = std::min(cutoffU(p.mix, c, eps), farthest / p.h);
  return p;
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
