#include "tools/corpus/corpus_score.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>

#include "model/camera.hpp"
#include "lighting/evaluator.hpp"
#include "lighting/planner.hpp"

namespace lucent::corpus {

using render::Method;

const std::vector<Method>& scoredMethods() {
  // auto first after the two that make no maps: its light-map bytes are
  // then its own (the renderer keeps every method's maps, so each later
  // method's count includes those before it).
  static const std::vector<Method> kMethods = [] {
    std::vector<Method> out = render::litMethods();
    std::stable_partition(out.begin(), out.end(), [](Method m) { return !render::usesLightMaps(m); });
    const auto first_maps = std::find_if(out.begin(), out.end(), render::usesLightMaps);
    std::rotate(first_maps, std::find(first_maps, out.end(), Method::automatic), out.end());
    return out;
  }();
  return kMethods;
}

const MethodScore* SceneScore::find(Method m) const {
  for (const MethodScore& s : methods)
    if (s.method == m) return &s;
  return nullptr;
}

namespace {

// Which surface each pixel shows, by the CPU evaluator's ray cast (-1: none).
std::vector<int> surfaceIds(const render::Scene& scene, int width, int height) {
  const render::CameraMatrices m = render::cameraMatrices(scene.camera, width, height);
  std::vector<int> ids(std::size_t(width) * height, -1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (auto hit = render::intersectScene(scene, m, render::pixelRay(m, x, y, width, height)))
        ids[std::size_t(y) * width + x] = hit->surface;
  return ids;
}

// p99.9 as compareImages takes it: the level past which at most a
// thousandth of the pixels (rounded down, at least one) lie.
int percentile999(const std::array<std::uint64_t, 256>& histogram, std::uint64_t pixels) {
  const std::uint64_t allowed = pixels - pixels * 999 / 1000;
  std::uint64_t above = 0;
  for (int i = 255; i >= 0; --i) {
    above += histogram[i];
    if (above > allowed) return i;
  }
  return 0;
}

void scoreSurfaces(MethodScore& out, const render::Image& ref, const std::vector<std::uint8_t>& covered,
                   const std::vector<int>& ids) {
  std::map<int, std::array<std::uint64_t, 256>> hist;
  std::map<int, int> worst;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!covered[i]) continue;
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(out.image.rgba[i * 4 + c]) - int(ref.rgba[i * 4 + c])));
    auto& h = hist[ids[i]];
    ++h[d];
    worst[ids[i]] = std::max(worst[ids[i]], d);
  }
  if (out.err.worst_x >= 0)
    out.worst_surface = ids[std::size_t(out.err.worst_y) * ref.width + out.err.worst_x];
  for (auto& [s, h] : hist) {
    SurfaceScore ss;
    ss.surface = s;
    for (std::uint64_t n : h) ss.pixels += n;
    ss.p999 = percentile999(h, ss.pixels);
    ss.max = worst[s];
    out.surfaces.push_back(ss);
  }
}

}  // namespace

SceneScore scoreScene(Display& display, const render::Scene& scene, const std::vector<Method>& methods,
                      const render::RendererDesc& desc, int frame) {
  SceneScore out;
  auto created = render::Renderer::create(display, scene, desc);
  if (!created) {
    out.error = created.error().message;
    return out;
  }
  render::Renderer& r = **created;
  if (Status s = r.render(Method::reference, frame); !s) {
    out.error = "reference: " + s.error().message;
    return out;
  }
  out.reference = r.readback();
  std::vector<std::uint8_t> covered;
  r.countFragments(&covered);
  for (std::uint8_t c : covered) out.covered += c != 0;
  const std::vector<int> ids = surfaceIds(scene, out.reference.width, out.reference.height);
  for (Method m : methods) {
    MethodScore ms;
    ms.method = m;
    if (Status s = r.render(m, frame); !s) {
      ms.error = s.error().message;
      out.methods.push_back(std::move(ms));
      continue;
    }
    ms.ok = true;
    ms.image = r.readback();
    ms.err = render::compareImages(ms.image, out.reference, covered);
    ms.light_map_bytes = r.lightMapBytes();
    ms.fallback_passes = r.fallbackPasses();
    scoreSurfaces(ms, out.reference, covered, ids);
    if (render::methodInfo(m).estimated && r.lastPlan()) {
      const render::Plan& plan = *r.lastPlan();
      ms.faded = plan.totals.faded > 0;
      for (SurfaceScore& ss : ms.surfaces) {
        if (ss.surface < 0 || ss.surface >= int(plan.surfaces.size())) continue;
        const render::SurfacePlan& sp = plan.surfaces[ss.surface];
        ss.estimated_error = sp.estimated_error;
        ss.error_bound = sp.error_bound;
        ss.faded = sp.faded_count > 0;
        ss.drawn = sp.kind;
      }
    }
    out.methods.push_back(std::move(ms));
  }
  out.ok = true;
  return out;
}

}  // namespace lucent::corpus
