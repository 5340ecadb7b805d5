#include "render/methods/light_resources.hpp"

#include <algorithm>
#include <cmath>

#include "lighting/evaluator.hpp"

namespace lucent::render {

namespace {

constexpr int kMaxOrbitSamples = 256;

double distanceToQuad(const Quad& q, const glm::dvec3& p) { return glm::length(p - nearestPointOnQuad(q, p)); }

// Integer frames that stand for a light's whole motion.
std::vector<int> sampleFrames(const Light& l) {
  if (!l.orbit.enabled) return {0};
  const int n = static_cast<int>(std::min<double>(std::ceil(l.orbit.period_frames), kMaxOrbitSamples));
  std::vector<int> frames;
  for (int k = 0; k < std::max(n, 1); ++k)
    frames.push_back(static_cast<int>(std::lround(k * l.orbit.period_frames / std::max(n, 1))));
  return frames;
}

}  // namespace

Status LightResources::init(const Caps& caps, const GlExt& ext, const LightMapDesc& map_desc,
                            const ShapeDesc& shape_desc, const SceneFrame& now) {
  auto maps = LightMapCache::create(caps, map_desc);
  if (!maps) return maps.error();
  maps_.emplace(std::move(maps.value()));
  shapes_.emplace(caps, ext, shape_desc);
  // Lights are cut where they fall below now.cutoff(), so that all of them
  // together leave out less than half a level.
  const double eps = now.cutoff();
  // Every map a point light will use, over its whole orbit.
  for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
    const Light& light = scene_.lights[l];
    if (light.type == LightType::spot) continue;
    const double reach = influenceRadius(light, eps);
    for (int f : sampleFrames(light)) {
      const glm::dvec3 pos = lightPositionAt(light, f);
      for (std::size_t s = 0; s < scene_.surfaces.size(); ++s) {
        if (!scene_.surfaces[s].planar) continue;  // lit per pixel
        const LightOnSurface p = placeLight(scene_.surfaces[s], now.surfaceFrame(s), light, pos, eps);
        // Not for a light the maps cannot draw there: it is lit per pixel.
        const Material& m = scene_.materials[scene_.surfaces[s].material];
        if (p.lit && distanceToQuad(scene_.surfaces[s].quad, pos) <= reach && mapFits(p, m.base_color))
          maps_->require(p.mix, p.needed_u, p.brightness * m.base_color, p.dim);
      }
    }
  }
  // Which of them the memory budget holds, before anything is planned.
  maps_->choose();
  return {};
}

void LightResources::ensureMaps() {
  if (maps_built_) return;
  maps_built_ = true;
  buildMaps();
}

bool LightResources::buildMaps() {
  const Status st = maps_->build(cache_);
  for (std::size_t i = map_notes_; i < maps_->notes().size(); ++i) warnings_.push_back(maps_->notes()[i]);
  map_notes_ = maps_->notes().size();
  if (!st && !maps_failed_) {
    maps_failed_ = true;
    warnings_.push_back(st.error().message + "; the lights it was for are drawn per pixel");
  }
  return st.ok();
}

const LightMapCache::Entry* LightResources::mapFor(std::size_t s, const LightOnSurface& p) {
  if (maps_failed_) return nullptr;
  // Uses are keyed by what the surface shows: c / D0 times its albedo.
  const glm::dvec3 b = p.brightness * scene_.materials[scene_.surfaces[s].material].base_color;
  const LightMapCache::Entry* map = maps_->lookup(p.mix, p.needed_u, b, p.dim);
  if (map) return map;
  if (!maps_->admit(p.mix, p.needed_u, b, p.dim) || !buildMaps()) return nullptr;
  return maps_->lookup(p.mix, p.needed_u, b, p.dim);
}

double LightResources::fittedExtent(int s, int l, const LightOnSurface& p, const LightMapCache::Entry& map) {
  FitMemo& m = fits_[std::uint64_t(s) * scene_.lights.size() + std::uint64_t(l)];
  if (m.needed_u != p.needed_u || m.mix.wc != p.mix.wc || m.mix.wl != p.mix.wl || m.mix.wq != p.mix.wq) {
    m.mix = p.mix;
    m.needed_u = p.needed_u;
    m.a = latticeFit(p.mix, map.mix, p.needed_u);
  }
  return map.u / m.a;
}

bool LightResources::mapFits(const LightOnSurface& p, const glm::dvec3& albedo) const {
  return maxChannel(p.brightness) <= kMaxMapColor &&
         mapCanDrawAtEither(p.mix, p.needed_u, p.brightness * albedo, maps_->size(), maps_->fineSize(),
                            maps_->desc().max_u, kMapPixelLevels, maps_->desc().lattice_steps, nullptr, p.dim);
}

}  // namespace lucent::render
