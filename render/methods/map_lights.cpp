#include "render/methods/map_lights.hpp"

#include <algorithm>

#include <glm/gtc/type_ptr.hpp>

#include "lighting/evaluator.hpp"
#include "lighting/planner.hpp"

namespace lucent::render {

MapLights::MapLights(FrameContext& ctx) : MethodUnit(ctx), nL_(ctx.scene.lights.size()) {
  const std::size_t nS = ctx.scene.surfaces.size();
  placed_.assign(nS * nL_, {});
  headroom_.assign(nS, 1.f);
  for (std::size_t l = 0; l < nL_; ++l)
    if (ctx.scene.lights[l].type != LightType::spot) map_lights_.push_back(int(l));
}

Status MapLights::init() {
  auto lm = ctx_.program({ProgramKind::lightmap});
  if (!lm) return lm.error();
  lightmap_ = *lm;
  LightResources& res = ctx_.lights;
  PlanDesc d;
  d.method = Method::multi;  // its maps' rules: kMapPixelLevels, no merges
  d.shapes = false;          // no cookies: spots per pixel
  d.width = ctx_.target.width();
  d.height = ctx_.target.height();
  d.l8_maps = res.maps().format() == MapFormat::l8;
  d.map_size = res.maps().size();
  d.map_fine_size = res.maps().fineSize() > 0 ? res.maps().fineSize() : -1;
  d.map_max_u = res.maps().desc().max_u;
  d.lattice_steps = res.maps().desc().lattice_steps;
  d.map_admits = [&res](const Mix& mix, double u, const glm::dvec3& b, double dim) {
    return res.maps().admit(mix, u, b, dim);
  };
  gather_.emplace(ctx_.scene, d);
  return {};
}

void MapLights::placeLights() {
  const Scene& scene = ctx_.scene;
  const SceneFrame& now = ctx_.now;
  LightResources& res = ctx_.lights;
  std::fill(placed_.begin(), placed_.end(), LightOnSurface{});
  pixel_lights_.resize(scene.surfaces.size());
  gather_->begin(now);
  for (std::size_t s = 0; s < scene.surfaces.size(); ++s) {
    const Surface& surface = scene.surfaces[s];
    std::vector<int>& pixel = pixel_lights_[s];
    pixel.clear();
    for (const Planner::Candidate& c : gather_->gatherOnly(int(s))) {
      if (!surface.planar) {
        pixel.push_back(c.light);  // no light map fits a curved piece
        continue;
      }
      LightOnSurface& p = placed(int(s), c.light);
      p = placeLight(surface, now.surfaceFrame(s), scene.lights[c.light], now.position(std::size_t(c.light)),
                     now.cutoff());
      if (c.pass == PassKind::pixel) {
        p.per_pixel = true;
        pixel.push_back(c.light);
      }
    }
    // Spots first, as the planner packs them.
    if (surface.planar)
      std::stable_partition(pixel.begin(), pixel.end(),
                            [&](int l) { return scene.lights[l].type == LightType::spot; });
  }
  if (!res.mapsBuilt()) return;
  // Every map this frame needs, made first: a build that runs out of memory
  // remakes all of them (smaller) or gives up on all, so no surface is
  // marked against maps that a later one's build replaced.
  for (std::size_t s = 0; s < scene.surfaces.size() && !res.mapsFailed(); ++s)
    for (int l : map_lights_)
      if (placed(int(s), l).lit && !placed(int(s), l).per_pixel) (void)res.mapFor(s, placed(int(s), l));
  // No map for a light (the maps ran out of GPU memory): per pixel.
  for (std::size_t s = 0; s < scene.surfaces.size(); ++s)
    for (int l : map_lights_) {
      LightOnSurface& p = placed(int(s), l);
      if (p.lit && !p.per_pixel && !res.mapFor(s, p)) {
        p.per_pixel = true;
        pixel_lights_[s].push_back(l);
      }
    }
}

int MapLights::lightsReaching(int surface) const {
  int n = 0;
  for (int l : map_lights_) n += placed(surface, l).lit && !placed(surface, l).per_pixel ? 1 : 0;
  const int pixel = int(pixel_lights_[surface].size()), per_pass = ctx_.lights_per_pass;
  return n + (pixel + per_pass - 1) / per_pass;
}

Status MapLights::drawPixelLights(int surface, glm::vec3 floor, glm::vec3 scale) {
  const std::vector<int>& lights = pixel_lights_[surface];
  // On a plane, not where accumulate's footprints found that none of them
  // lands on the quad.
  bool any = !ctx_.scene.surfaces[surface].planar && !lights.empty();
  for (int l : lights) any = any || placed(surface, l).lit;
  if (!any) return {};
  const int n = static_cast<int>(lights.size()), per_pass = ctx_.lights_per_pass;
  for (int first = 0; first < n; first += per_pass) {
    auto p = ctx_.program({ProgramKind::spot_pass, std::min(per_pass, n - first)});
    if (!p) return p.error();
    ctx_.cache.useProgram((*p)->program.id());
    ctx_.setViewProj((*p)->view_proj);
    glUniform3f((*p)->ambient, 0.f, 0.f, 0.f);
    glUniform3fv((*p)->floor, 1, glm::value_ptr(floor));
    glUniform3fv((*p)->scale, 1, glm::value_ptr(scale));
    ctx_.setLightUniforms(**p, lights.data() + first);
    ctx_.drawSurface(surface);
    ++ctx_.stats.fallback_passes;
  }
  return {};
}

void MapLights::useConstantLight(glm::vec3 value) {
  const SurfaceProgram& p = *lightmap_;
  ctx_.cache.useProgram(p.program.id());
  ctx_.cache.bindTexture(0, ctx_.whiteTexture());
  glUniform4f(p.texgen_s, 0, 0, 0, 0.5f);
  glUniform4f(p.texgen_t, 0, 0, 0, 0.5f);
  glUniform3f(p.color, 0, 0, 0);
  glUniform3fv(p.floor, 1, glm::value_ptr(value));
}

void MapLights::drawMapLights(int s, glm::vec3 scale, bool clip) {
  const SurfaceProgram& prog = *lightmap_;
  for (int l : map_lights_) {
    const LightOnSurface& p = placed(s, l);
    if (!p.lit || p.per_pixel) continue;
    const LightMapCache::Entry* map = ctx_.lights.mapFor(std::size_t(s), p);
    if (!map) continue;  // the GL could not make its map: this light is skipped
    const TexgenMatrix tg = lightTexgen(ctx_.now.surfaceFrame(std::size_t(s)), p, ctx_.lights.fittedExtent(s, l, p, *map));
    ctx_.cache.useProgram(prog.program.id());
    ctx_.cache.bindTexture(0, map->texture.id());
    glUniform4fv(prog.texgen_s, 1, glm::value_ptr(ctx_.camera.rowToGpu(tg.row_s)));
    glUniform4fv(prog.texgen_t, 1, glm::value_ptr(ctx_.camera.rowToGpu(tg.row_t)));
    const glm::vec3 color = glm::vec3(p.brightness) * scale;
    glUniform3fv(prog.color, 1, glm::value_ptr(color));
    ctx_.cache.setDepth({true, GL_EQUAL, false});
    ctx_.drawClipRect(clip ? clip_first_[std::size_t(s) * nL_ + l] : -1, s);
  }
  ctx_.cache.setScissor({});
}

}  // namespace lucent::render
