#include "support/method_compare.hpp"

#include <algorithm>
#include <cmath>

namespace lucent::test {

MethodRun runAgainstReference(Display& display, const render::Scene& scene, render::Method method,
                              const render::RendererDesc& desc, int frame) {
  MethodRun out;
  auto r = render::Renderer::create(display, scene, desc);
  if (!r) {
    out.error = r.error().message;
    return out;
  }
  render::Renderer& rr = **r;
  if (Status s = rr.render(render::Method::reference, frame); !s) {
    out.error = s.error().message;
    return out;
  }
  out.reference = rr.readback();
  // Its passes summed in a half-float light buffer round once.
  const int lpp = std::max(rr.lightsPerReferencePass(), 1);
  out.reference_passes = rr.usesLightBuffer() ? 1 : std::max(1, int((scene.lights.size() + lpp - 1) / lpp));
  std::vector<std::uint8_t> covered;
  rr.countFragments(&covered);
  if (Status s = rr.render(method, frame); !s) {
    out.error = s.error().message;
    return out;
  }
  out.image = rr.readback();
  out.passes = rr.frameCounters().passes;
  out.draw_calls = rr.frameCounters().draw_calls;
  out.fallback_passes = rr.fallbackPasses();
  out.light_map_bytes = rr.lightMapBytes();
  out.light_maps = rr.lightMaps() ? rr.lightMaps()->count() : 0;
  if (rr.lightMaps()) {
    std::vector<std::pair<int, int>> points;
    for (const auto& e : rr.lightMaps()->entries()) {
      out.max_u = std::max(out.max_u, e.u);
      if (std::find(points.begin(), points.end(), std::make_pair(e.point.i, e.point.j)) == points.end())
        points.emplace_back(e.point.i, e.point.j);
    }
    out.lattice_points = int(points.size());
  }
  out.fragments = rr.countFragments();
  out.err = render::compareImages(out.image, out.reference, covered);
  out.ok = true;
  return out;
}

int referenceRoundingMax(int passes) { return passes > 1 ? (passes + 1) / 2 : 0; }

int referenceRoundingP999(int passes) {
  return passes > 1 ? int(std::ceil(3.3 * std::sqrt((passes - 1) / 12.0))) : 0;
}

void printRun(const char* what, const MethodRun& r) {
  std::printf("%-44s max %3d @%d,%d  p99.9 %3d  psnr %6.2f  passes %4llu  fallback %3llu  frags %8llu  maps %d (%zu B, U <= %.1f)\n",
              what, r.err.max, r.err.worst_x, r.err.worst_y, r.err.p999, r.err.psnr, static_cast<unsigned long long>(r.passes),
              static_cast<unsigned long long>(r.fallback_passes),
              static_cast<unsigned long long>(r.fragments), r.light_maps, r.light_map_bytes, r.max_u);
}

}  // namespace lucent::test
