#include "render/methods/map_lights.hpp"

#include <algorithm>

#include <glm/gtc/type_ptr.hpp>

#include "lighting/evaluator.hpp"
#include "lighting/planner.hpp"

namespace lucent::render {

namespace {
double distanceToQuad(const Quad& q, const glm::dvec3& p) { return glm::length(p - nearestPointOnQuad(q, p)); }
}  // namespace

MapLights::MapLights(FrameContext& ctx) : MethodUnit(ctx), nL_(ctx.scene.lights.size()) {
  const std::size_t nS = ctx.scene.surfaces.size();
  placed_.assign(nS * nL_, {});
  headroom_.assign(nS, 1.f);
  for (std::size_t l = 0; l < nL_; ++l)
    (ctx.scene.lights[l].type == LightType::spot ? spot_lights_ : map_lights_).push_back(int(l));
}

Status MapLights::init() {
  auto lm = ctx_.program({ProgramKind::lightmap});
  if (!lm) return lm.error();
  lightmap_ = *lm;
  return {};
}

void MapLights::placeLights() {
  const Scene& scene = ctx_.scene;
  const SceneFrame& now = ctx_.now;
  LightResources& res = ctx_.lights;
  curved_lit_.assign(scene.surfaces.size(), false);
  for (std::size_t s = 0; s < scene.surfaces.size(); ++s) {
    const Surface& surface = scene.surfaces[s];
    for (std::size_t l = 0; l < nL_; ++l) {
      const glm::dvec3& pos = now.position(l);
      LightOnSurface& p = placed_[s * nL_ + l];
      if (!surface.planar) {
        // No light map fits a curved piece: its lights go per pixel.
        p = {};
        const auto& [c, r] = now.bounds(s);
        if (glm::length(pos - c) <= now.reach(l) + r) curved_lit_[s] = true;
        continue;
      }
      p = placeLight(surface, now.surfaceFrame(s), scene.lights[l], pos, now.cutoff());
      if (p.lit && distanceToQuad(surface.quad, pos) > now.reach(l)) p.lit = false;
    }
  }
  pixel_lights_.resize(scene.surfaces.size());
  const bool l8 = res.mapCache() && res.maps().format() == MapFormat::l8;
  // Every map this frame needs, made first: a build that runs out of memory
  // remakes all of them (smaller) or gives up on all, so no surface is
  // marked against maps that a later one's build replaced.
  if (res.mapsBuilt())
    for (std::size_t s = 0; s < scene.surfaces.size() && !res.mapsFailed(); ++s)
      if (scene.surfaces[s].planar)
        for (int l : map_lights_)
          if (placed_[s * nL_ + l].lit) (void)res.mapFor(s, placed_[s * nL_ + l]);
  for (std::size_t s = 0; s < scene.surfaces.size(); ++s) {
    std::vector<int>& out = pixel_lights_[s];
    if (!scene.surfaces[s].planar) {
      out = ctx_.allLights();
      continue;
    }
    out = spot_lights_;
    const glm::dvec3& albedo = scene.materials[scene.surfaces[s].material].base_color;
    // No map for a light (the maps ran out of GPU memory), one its maps
    // cannot draw (its tail past the largest extent, too fine a peak for
    // the map's texels), one too bright for an 8-bit map: per pixel, in
    // that order.
    for (int l : map_lights_) {
      LightOnSurface& p = placed_[s * nL_ + l];
      if (p.lit && res.mapsBuilt() && !res.mapFor(s, p)) {
        out.push_back(l);
        p.per_pixel = true;
      }
    }
    for (int l : map_lights_) {
      LightOnSurface& p = placed_[s * nL_ + l];
      if (p.lit && !p.per_pixel && !res.mapCanDrawPair(s, std::size_t(l), p, albedo)) {
        out.push_back(l);
        p.per_pixel = true;
      }
    }
    if (!l8) continue;
    for (int l : map_lights_) {
      LightOnSurface& p = placed_[s * nL_ + l];
      if (p.lit && !p.per_pixel && tooBrightForL8Map(maxChannel(p.brightness), maxChannel(albedo))) {
        out.push_back(l);
        p.per_pixel = true;  // no map pass: drawPixelLights draws it
      }
    }
  }
}

int MapLights::lightsReaching(int surface) const {
  int n = 0;
  for (int l : map_lights_) n += placed(surface, l).lit && !placed(surface, l).per_pixel ? 1 : 0;
  const std::vector<int>& pixel = pixel_lights_[surface];
  bool any = false;
  for (int l : pixel) any = any || placed(surface, l).lit;
  if (!ctx_.scene.surfaces[surface].planar) any = curved_lit_[surface];
  const int per_pass = ctx_.lights_per_pass;
  return n + (any ? (int(pixel.size()) + per_pass - 1) / per_pass : 0);
}

Status MapLights::drawPixelLights(int surface, glm::vec3 floor, glm::vec3 scale) {
  const std::vector<int>& lights = pixel_lights_[surface];
  bool any = false;
  for (int l : lights) any = any || placed(surface, l).lit;
  if (!ctx_.scene.surfaces[surface].planar) any = curved_lit_[surface];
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
