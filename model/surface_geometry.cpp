#include "model/surface_geometry.hpp"

namespace lucent::render {

void appendVertex(std::vector<float>& out, const glm::vec3& p, const glm::vec3& n, const glm::vec2& uv,
                  const glm::vec2& ab) {
  out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y, ab.x, ab.y});
}

void appendQuadVertices(std::vector<float>& out, const Surface& s, const glm::dvec3& origin, glm::dvec2 lo,
                        glm::dvec2 hi) {
  const Quad& q = s.quad;
  const glm::vec3 n(quadNormal(q));
  const glm::dvec2 corners[6] = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}};
  for (const glm::dvec2& ab : corners)
    appendVertex(out, glm::vec3(q.origin - origin + ab.x * q.u + ab.y * q.v), n, glm::vec2(ab * s.uv_scale), glm::vec2(ab));
}

void appendSurfaceVertices(std::vector<float>& out, const Surface& s, const glm::dvec3& origin) {
  if (!s.mesh) {
    appendQuadVertices(out, s, origin, {0, 0}, {1, 1});
    return;
  }
  const QuadParams qp = quadParams(s.quad);
  for (const MeshVertex& mv : s.mesh->vertices)
    appendVertex(out, glm::vec3(glm::dvec3(mv.position) - origin), mv.normal, mv.uv, glm::vec2(paramsOf(s.quad, qp, glm::dvec3(mv.position))));
}

}  // namespace lucent::render
