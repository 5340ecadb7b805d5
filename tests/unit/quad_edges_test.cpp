// QuadEdges (lighting/quad_edges.hpp): whether a disc meets a convex quad,
// the tiler's exact test of a light against a tile, against the distance to
// every edge measured one by one.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lighting/quad_edges.hpp"

namespace {

using lucent::render::QuadEdges;

double segmentDistance(glm::dvec2 c, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 e = b - a;
  const double t = std::clamp(glm::dot(c - a, e) / glm::dot(e, e), 0.0, 1.0);
  return glm::length(a + t * e - c);
}

bool inside(const glm::dvec2* p, glm::dvec2 c) {
  int left = 0, right = 0;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 e = p[(i + 1) % 4] - p[i], to = c - p[i];
    const double cross = e.x * to.y - e.y * to.x;
    left += cross >= 0, right += cross <= 0;
  }
  return left == 4 || right == 4;
}

TEST(QuadEdges, ADiscMeetsAQuadWhereItHoldsItsCentreOrReachesAnEdge) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int met = 0, missed = 0, by_an_edge = 0;
  for (int q = 0; q < 200; ++q) {
    // A trapezoid, as a window tile is in the plane seen in perspective:
    // a wider near side, skewed; every other one wound the other way.
    const double w0 = 0.5 + unit(rng), w1 = 0.2 + unit(rng), h = 0.3 + unit(rng), skew = unit(rng) - 0.5;
    glm::dvec2 p[4] = {{-w0, 0}, {w0, 0}, {skew + w1, h}, {skew - w1, h}};
    if (q % 2) std::swap(p[1], p[3]);
    const QuadEdges edges(p);
    for (int d = 0; d < 500; ++d) {
      const glm::dvec2 c(4 * unit(rng) - 2, 4 * unit(rng) - 1.5);
      const double r = 0.6 * unit(rng);
      double nearest = 1e30;
      for (int i = 0; i < 4; ++i) nearest = std::min(nearest, segmentDistance(c, p[i], p[(i + 1) % 4]));
      const bool holds = inside(p, c);
      if (std::abs(nearest - r) < 1e-9) continue;  // on the edge within rounding
      const bool meets = holds || nearest <= r;
      EXPECT_EQ(edges.meetDisc(c, r), meets) << "quad " << q << " centre " << c.x << ", " << c.y << " r " << r;
      met += meets, missed += !meets, by_an_edge += meets && !holds;
    }
  }
  // Each case seen many times: inside, outside but within reach, out of reach.
  EXPECT_GT(by_an_edge, 5000);
  EXPECT_GT(met - by_an_edge, 5000);
  EXPECT_GT(missed, 5000);
}

}  // namespace
