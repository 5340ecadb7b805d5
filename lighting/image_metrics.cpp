#include "lighting/image_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace lucent::render {

ImageError compareImages(const Image& got, const Image& want, const std::vector<std::uint8_t>& covered) {
  ImageError e;
  if (got.width != want.width || got.height != want.height) return e;
  std::array<std::uint64_t, 256> histogram{};
  double sq = 0;
  for (int y = 0; y < got.height; ++y)
    for (int x = 0; x < got.width; ++x) {
      const size_t i = static_cast<size_t>(y) * got.width + x;
      if (!covered.empty() && !covered[i]) continue;
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(int(got.rgba[i * 4 + c]) - int(want.rgba[i * 4 + c]));
        worst = std::max(worst, d);
        sq += double(d) * d;
      }
      ++histogram[worst];
      ++e.pixels;
      if (worst > e.max || e.worst_x < 0) {
        if (worst > e.max) e.max = worst;
        e.worst_x = x, e.worst_y = y;
      }
    }
  if (!e.pixels) return e;
  const std::uint64_t allowed = e.pixels - e.pixels * 999 / 1000;
  std::uint64_t above = 0;
  for (int i = 255; i >= 0; --i) {
    above += histogram[i];
    if (above > allowed) {
      e.p999 = i;
      break;
    }
  }
  e.rmse = std::sqrt(sq / (3.0 * e.pixels));
  e.psnr = e.rmse > 0 ? 20.0 * std::log10(255.0 / e.rmse) : std::numeric_limits<double>::infinity();
  return e;
}

}  // namespace lucent::render
