#pragma once
// Holds a GPU image to the CPU evaluator, pixel by pixel, in 8-bit levels.
#include <cstddef>
#include <string>
#include <vector>

#include "model/image.hpp"
#include "model/scene.hpp"

namespace lucent::test {

enum class Expect { lit, albedo };

struct PixelDiff {
  std::size_t compared = 0;    // interior pixels checked
  std::size_t background = 0;  // pixels where no surface is hit
  std::size_t background_wrong = 0;
  int max = 0;                 // worst channel difference, levels
  int p999 = 0;                // 99.9th percentile of per-pixel worst channel
  double rmse = 0;
  std::vector<std::size_t> histogram = std::vector<std::size_t>(256, 0);
  std::string worst;  // where and what, for failure messages
  std::size_t over(int levels) const;  // pixels differing by more than `levels`
};

// Compares every `stride`-th pixel (in x and y) whose centre and four
// neighbours' centres hit the same surface: silhouettes and surface seams
// are rasterization's business, not lighting's.
PixelDiff compareWithEvaluator(const render::Scene& scene, const render::Image& image, int frame,
                               int stride = 1, Expect expect = Expect::lit);

}  // namespace lucent::test
