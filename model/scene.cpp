#include "model/scene.hpp"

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

namespace {

void buildNode(Mesh& m, const std::vector<glm::dvec3>& centre, int first, int count) {
  constexpr int kLeaf = 4;
  const int index = int(m.bvh.size());
  m.bvh.emplace_back();
  glm::dvec3 lo(1e300), hi(-1e300), clo(1e300), chi(-1e300);
  for (int i = first; i < first + count; ++i) {
    const int t = m.bvh_triangles[size_t(i)];
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p(m.vertices[size_t(3 * t + k)].position);
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    clo = glm::min(clo, centre[size_t(t)]), chi = glm::max(chi, centre[size_t(t)]);
  }
  m.bvh[size_t(index)].lo = lo;
  m.bvh[size_t(index)].hi = hi;
  const glm::dvec3 ext = chi - clo;
  if (count <= kLeaf || std::max({ext.x, ext.y, ext.z}) <= 0) {
    m.bvh[size_t(index)].first = first;
    m.bvh[size_t(index)].count = count;
    return;
  }
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  auto begin = m.bvh_triangles.begin() + first;
  std::nth_element(begin, begin + count / 2, begin + count,
                   [&](int a, int b) { return centre[size_t(a)][axis] < centre[size_t(b)][axis]; });
  buildNode(m, centre, first, count / 2);
  m.bvh[size_t(index)].right = int(m.bvh.size());
  buildNode(m, centre, first + count / 2, count - count / 2);
}

}  // namespace

void buildBvh(Mesh& m) {
  const int n = int(m.vertices.size() / 3);
  m.bvh.clear();
  m.bvh_triangles.resize(size_t(n));
  std::vector<glm::dvec3> centre(static_cast<size_t>(n));
  for (int t = 0; t < n; ++t) {
    m.bvh_triangles[size_t(t)] = t;
    centre[size_t(t)] = (glm::dvec3(m.vertices[size_t(3 * t)].position) + glm::dvec3(m.vertices[size_t(3 * t + 1)].position) +
                         glm::dvec3(m.vertices[size_t(3 * t + 2)].position)) / 3.0;
  }
  if (n > 0) buildNode(m, centre, 0, n);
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

OrbitBasis orbitBasis(const glm::dvec3& axis) {
  const glm::dvec3 k = glm::normalize(axis);
  // e1 = normalize(cross(k, z)), or cross(k, x) when k is parallel to z.
  glm::dvec3 c = glm::cross(k, glm::dvec3(0, 0, 1));
  if (glm::length(c) < 1e-12) c = glm::cross(k, glm::dvec3(1, 0, 0));
  const glm::dvec3 e1 = glm::normalize(c);
  return {e1, glm::cross(k, e1)};
}

glm::dvec3 orbitPositionAt(const Orbit& o, const OrbitBasis& basis, int frame) {
  const double a = 2.0 * std::numbers::pi * frame / o.period_frames;
  return o.center + o.radius * (std::cos(a) * basis.e1 + std::sin(a) * basis.e2);
}

glm::dvec3 lightPositionAt(const Light& light, int frame) {
  if (!light.orbit.enabled) return light.position;
  return orbitPositionAt(light.orbit, orbitBasis(light.orbit.axis), frame);
}

}  // namespace lucent::render
