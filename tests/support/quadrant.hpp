#pragma once
// Light maps and cookies are stored as the quadrant [N/2, N) x [N/2, N) of
// their N x N images (lighting/light_math.hpp): the whole image again, for
// tests that sample it on the CPU as the definitions do, and that sampling.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "lighting/light_math.hpp"

namespace lucent::test {

inline std::vector<float> fullFromQuadrant(const std::vector<float>& quadrant, int n) {
  const int m = render::quadrantSide(n);
  std::vector<float> full(std::size_t(n) * n, 0.f);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int qx = x >= m ? x - m : m - 1 - x, qy = y >= m ? y - m : m - 1 - y;
      full[std::size_t(y) * n + x] = quadrant[std::size_t(qy) * m + qx];
    }
  return full;
}

// GL_LINEAR with CLAMP_TO_EDGE of an n x n image at texture coordinate
// (s, t), texel centres at (i + 0.5) / n, in double.
inline double sampleBilinear(const std::vector<float>& image, int n, double s, double t) {
  const double x = std::clamp(s * n - 0.5, 0.0, n - 1.0), y = std::clamp(t * n - 0.5, 0.0, n - 1.0);
  const int i = std::min(int(x), n - 2), j = std::min(int(y), n - 2);
  const double fx = x - i, fy = y - j;
  const auto at = [&](int a, int b) { return double(image[std::size_t(b) * n + a]); };
  return (at(i, j) * (1 - fx) + at(i + 1, j) * fx) * (1 - fy) + (at(i, j + 1) * (1 - fx) + at(i + 1, j + 1) * fx) * fy;
}

}  // namespace lucent::test
