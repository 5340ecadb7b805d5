#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lucent::render {

glm::dvec3 quadNormal(const Quad& q) { return glm::normalize(glm::cross(q.u, q.v)); }

std::pair<glm::dvec3, double> boundingSphere(const Surface& s) {
  const Quad& q = s.quad;
  const glm::dvec3 c = q.origin + 0.5 * (q.u + q.v);
  double r = std::max(glm::length(0.5 * (q.u + q.v)), glm::length(0.5 * (q.u - q.v)));
  if (s.mesh && !s.planar) {
    r = 0;
    for (const MeshVertex& v : s.mesh->vertices) r = std::max(r, glm::length(glm::dvec3(v.position) - c));
  }
  return {c, r};
}

QuadParams quadParams(const Quad& q) {
  const glm::dmat2 g(glm::dot(q.u, q.u), glm::dot(q.u, q.v), glm::dot(q.u, q.v), glm::dot(q.v, q.v));
  QuadParams p;
  const double det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
  if (std::abs(det) > 0) p.inv_gram = glm::inverse(g);
  return p;
}

glm::dvec3 nearestPointOnQuad(const Quad& q, const glm::dvec3& p) {
  const glm::dvec2 ab = glm::clamp(paramsOf(q, quadParams(q), p), 0.0, 1.0);
  return q.origin + ab.x * q.u + ab.y * q.v;
}

glm::dvec3 lightPositionAt(const Light& light, int frame) {
  if (!light.orbit.enabled) return light.position;
  const Orbit& o = light.orbit;
  const glm::dvec3 k = glm::normalize(o.axis);
  // e1 = normalize(cross(k, z)), or cross(k, x) when k is parallel to z.
  glm::dvec3 c = glm::cross(k, glm::dvec3(0, 0, 1));
  if (glm::length(c) < 1e-12) c = glm::cross(k, glm::dvec3(1, 0, 0));
  const glm::dvec3 e1 = glm::normalize(c);
  const glm::dvec3 e2 = glm::cross(k, e1);
  const double a = 2.0 * std::numbers::pi * frame / o.period_frames;
  return o.center + o.radius * (std::cos(a) * e1 + std::sin(a) * e2);
}

}  // namespace lucent::render
