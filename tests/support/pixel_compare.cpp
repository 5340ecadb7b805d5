#include "support/pixel_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "model/camera.hpp"
#include "lighting/evaluator.hpp"

namespace lucent::test {

std::size_t PixelDiff::over(int levels) const {
  std::size_t n = 0;
  for (int i = levels + 1; i < 256; ++i) n += histogram[i];
  return n;
}

PixelDiff compareWithEvaluator(const render::Scene& scene, const render::Image& image, int frame,
                               int stride, Expect expect) {
  using namespace render;
  PixelDiff d;
  const int w = image.width, h = image.height;
  const CameraMatrices m = cameraMatrices(scene.camera, w, h);
  const auto lights = lightPositionsAt(scene, frame);
  auto hitAt = [&](int x, int y) -> int {
    if (x < 0 || y < 0 || x >= w || y >= h) return -2;
    auto hit = intersectScene(scene, m, pixelRay(m, x, y, w, h));
    return hit ? hit->surface : -1;
  };
  double sq = 0;
  for (int y = 0; y < h; y += stride) {
    for (int x = 0; x < w; x += stride) {
      auto hit = intersectScene(scene, m, pixelRay(m, x, y, w, h));
      const int id = hit ? hit->surface : -1;
      if (hitAt(x - 1, y) != id || hitAt(x + 1, y) != id || hitAt(x, y - 1) != id ||
          hitAt(x, y + 1) != id)
        continue;
      const std::uint8_t* px = image.at(x, y);
      if (!hit) {
        ++d.background;
        if (px[0] || px[1] || px[2]) ++d.background_wrong;
        continue;
      }
      glm::dvec3 want;
      if (expect == Expect::lit) {
        want = shade(scene, lights, *hit);
      } else {
        want = albedo(scene.materials[scene.surfaces[hit->surface].material], hit->uv);
      }
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        const int diff = std::abs(int(px[c]) - toLevel(want[c]));
        worst = std::max(worst, diff);
        sq += double(diff) * diff;
      }
      ++d.compared;
      ++d.histogram[worst];
      if (worst > d.max) {
        d.max = worst;
        std::ostringstream o;
        o << "pixel (" << x << ", " << y << ") surface " << hit->surface << ": got " << int(px[0])
          << "," << int(px[1]) << "," << int(px[2]) << " want " << toLevel(want[0]) << ","
          << toLevel(want[1]) << "," << toLevel(want[2]);
        d.worst = o.str();
      }
    }
  }
  if (d.compared) {
    d.rmse = std::sqrt(sq / (3.0 * d.compared));
    const std::size_t limit = d.compared - d.compared * 999 / 1000;  // pixels allowed above p999
    std::size_t above = 0;
    for (int i = 255; i >= 0; --i) {
      above += d.histogram[i];
      if (above > limit) {
        d.p999 = i;
        break;
      }
    }
  }
  return d;
}

}  // namespace lucent::test
