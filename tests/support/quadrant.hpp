#pragma once
// Light maps and cookies are stored as the quadrant [N/2, N) x [N/2, N) of
// their N x N images (render/light_math.hpp): the whole image again, for
// tests that sample it on the CPU as the definitions do.
#include <cstddef>
#include <vector>

namespace lucent::test {

inline std::vector<float> fullFromQuadrant(const std::vector<float>& quadrant, int n) {
  const int m = n / 2;
  std::vector<float> full(std::size_t(n) * n, 0.f);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int qx = x >= m ? x - m : m - 1 - x, qy = y >= m ? y - m : m - 1 - y;
      full[std::size_t(y) * n + x] = quadrant[std::size_t(qy) * m + qx];
    }
  return full;
}

}  // namespace lucent::test
