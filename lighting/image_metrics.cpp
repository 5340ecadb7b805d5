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

Image differenceHeatMap(const Image& got, const Image& want, const std::vector<std::uint8_t>& covered) {
  if (got.width != want.width || got.height != want.height) return {};
  // Black at d = 0, then t = 1 + log2(d) / 2 over the stops: d = 1, 4, 16, 64, 256.
  static constexpr std::array<std::array<double, 3>, 6> kStops = {{
      {0, 0, 0}, {20, 30, 140}, {150, 40, 160}, {230, 50, 40}, {255, 180, 0}, {255, 255, 255}}};
  Image out(got.width, got.height);
  for (int y = 0; y < got.height; ++y)
    for (int x = 0; x < got.width; ++x) {
      const size_t i = static_cast<size_t>(y) * got.width + x;
      std::uint8_t* o = &out.rgba[i * 4];
      o[3] = 255;
      if (!covered.empty() && !covered[i]) {
        o[0] = o[1] = o[2] = 40;
        continue;
      }
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(got.rgba[i * 4 + c]) - int(want.rgba[i * 4 + c])));
      if (worst == 0) {
        o[0] = o[1] = o[2] = 0;
        continue;
      }
      const double t = std::min(5.0, 1.0 + std::log2(double(worst)) / 2.0);
      const int k = std::min(4, int(t));
      const double f = t - k;
      for (int c = 0; c < 3; ++c) o[c] = std::uint8_t(std::lround(kStops[k][c] + f * (kStops[k + 1][c] - kStops[k][c])));
    }
  return out;
}

}  // namespace lucent::render
