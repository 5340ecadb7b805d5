#include "model/image.hpp"

#include <algorithm>
#include <cmath>

namespace lucent::render {

bool isPowerOfTwo(int v) { return v > 0 && (v & (v - 1)) == 0; }

int nextPowerOfTwo(int v) {
  int p = 1;
  while (p < v && p < (1 << 30)) p <<= 1;
  return p;
}

Image resizeBilinear(const Image& src, int width, int height) {
  Image dst(width, height);
  const double sx = static_cast<double>(src.width) / width;
  const double sy = static_cast<double>(src.height) / height;
  for (int y = 0; y < height; ++y) {
    const double fy = std::clamp((y + 0.5) * sy - 0.5, 0.0, src.height - 1.0);
    const int y0 = static_cast<int>(fy);
    const int y1 = std::min(y0 + 1, src.height - 1);
    const double ty = fy - y0;
    for (int x = 0; x < width; ++x) {
      const double fx = std::clamp((x + 0.5) * sx - 0.5, 0.0, src.width - 1.0);
      const int x0 = static_cast<int>(fx);
      const int x1 = std::min(x0 + 1, src.width - 1);
      const double tx = fx - x0;
      for (int c = 0; c < 4; ++c) {
        const double top = src.at(x0, y0)[c] * (1 - tx) + src.at(x1, y0)[c] * tx;
        const double bottom = src.at(x0, y1)[c] * (1 - tx) + src.at(x1, y1)[c] * tx;
        dst.at(x, y)[c] = static_cast<std::uint8_t>(std::lround(top * (1 - ty) + bottom * ty));
      }
    }
  }
  return dst;
}

Image toPowerOfTwo(const Image& src, int max_size) {
  const int w = std::min(nextPowerOfTwo(src.width), max_size);
  const int h = std::min(nextPowerOfTwo(src.height), max_size);
  if (w == src.width && h == src.height) return src;
  return resizeBilinear(src, w, h);
}

}  // namespace lucent::render
