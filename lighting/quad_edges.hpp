#pragma once
// A convex quadrilateral's edges in a plane, set up once for the many discs
// tested against it (the planner's tiles: docs/planner.md, "Tiles").
#include <algorithm>

#include <glm/glm.hpp>

namespace lucent::render {

// Either winding.
struct QuadEdges {
  glm::dvec2 a[4], e[4];
  double inv_len2[4] = {};
  double winding = 0;  // the sign of the quad's area: +1 counter-clockwise, -1 clockwise, 0 degenerate
  QuadEdges() = default;
  explicit QuadEdges(const glm::dvec2* p) {
    double area2 = 0;
    for (int i = 0; i < 4; ++i) {
      a[i] = p[i], e[i] = p[(i + 1) % 4] - p[i], inv_len2[i] = 1 / std::max(glm::dot(e[i], e[i]), 1e-300);
      area2 += p[i].x * p[(i + 1) % 4].y - p[(i + 1) % 4].x * p[i].y;
    }
    winding = area2 > 0 ? 1.0 : area2 < 0 ? -1.0 : 0.0;
  }
  // Whether the disc (c, r) meets the quad: c inside, or an edge within r of
  // it. Inside first, without branches: a tile's lights are mostly small
  // discs inside it, which then skip the edges' distances. Outside, only
  // the edges c is past can hold the quad's point nearest c (a convex
  // polygon's), so only those are measured.
  bool meetDisc(glm::dvec2 c, double r) const {
    int left = 1, right = 1;
    double cross[4];
    for (int i = 0; i < 4; ++i) {
      cross[i] = e[i].x * (c.y - a[i].y) - e[i].y * (c.x - a[i].x);
      left &= int(cross[i] >= 0), right &= int(cross[i] <= 0);
    }
    if (left | right) return true;
    for (int i = 0; i < 4; ++i) {
      if (winding * cross[i] > 0) continue;  // inside this edge's line
      const glm::dvec2 to = c - a[i];
      const double t = std::clamp(glm::dot(to, e[i]) * inv_len2[i], 0.0, 1.0);
      const glm::dvec2 off = t * e[i] - to;
      if (glm::dot(off, off) <= r * r) return true;  // squared: no root an edge
    }
    return false;
  }
};

}  // namespace lucent::render
