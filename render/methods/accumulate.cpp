// accumulate: ambient plus each light's map added, footprint-clipped, then
// multiplied by albedo (docs/architecture.md, "Methods"); in a half-float
// light buffer where the device renders to one, else in the 8-bit frame
// over a per-surface headroom.
#include <algorithm>

#include <glm/gtc/type_ptr.hpp>

#include "lighting/evaluator.hpp"
#include "render/methods/map_lights.hpp"

namespace lucent::render {

namespace {

class Accumulate final : public MapLights {
 public:
  using MapLights::MapLights;

  Status init() override {
    if (Status st = MapLights::init(); !st) return st;
    auto as = ctx_.program({ProgramKind::albedo_scaled});
    if (!as) return as.error();
    albedo_scaled_ = *as;
    // Its final multiply (useResolve), made now so that a failure shows at init.
    if (auto rs = ctx_.program({ProgramKind::resolve}); !rs) return rs.error();
    return {};
  }

  Status draw(Method) override {
    ctx_.lights.ensureMaps();
    // Made on the first accumulate frame (or reference's past one pass): 8
    // bytes a pixel the other methods need not hold.
    light_ = ctx_.lightBuffer(LightBufferUse::sum, "accumulate", "summing in the 8-bit framebuffer with headroom");
    placeLights();
    return light_ ? drawInLightBuffer() : drawWithHeadroom();
  }

 private:
  // Ambient and lights summed in the half-float light buffer, then
  // multiplied by albedo into the frame: no 8-bit rounding per light pass.
  Status drawInLightBuffer();
  // 8-bit: each surface stores k * E in the framebuffer; the final multiply
  // by albedo / k undoes it. headroom_[s] holds this frame's k per surface.
  Status drawWithHeadroom();
  Status drawLights();
  double estimatePeakIrradiance(int surface) const;

  const SurfaceProgram* albedo_scaled_ = nullptr;
  const LightBuffer* light_ = nullptr;  // this frame's, or null
};

Status Accumulate::drawInLightBuffer() {
  StateCache& cache = ctx_.cache;
  std::fill(headroom_.begin(), headroom_.end(), 1.f);
  cache.setLightTarget(light_->fbo.id());
  cache.bindFramebuffer(light_->fbo.id());
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClear(GL_COLOR_BUFFER_BIT);  // depth is shared and already cleared
  if (Status st = drawLights(); !st) return st;
  cache.bindFramebuffer(ctx_.target.framebuffer());
  auto rs = useResolve(ctx_, *light_, false);
  if (!rs) return rs.error();
  ctx_.drawSurfaces(**rs);
  return {};
}

Status Accumulate::drawWithHeadroom() {
  constexpr double kMargin = 1.1, kMinK = 0.5, kMaxK = 16;
  for (std::size_t s = 0; s < ctx_.scene.surfaces.size(); ++s) {
    switch (ctx_.desc.headroom) {
      case RendererDesc::Headroom::adaptive:
        headroom_[s] = float(std::clamp(1.0 / (kMargin * estimatePeakIrradiance(int(s))), kMinK, kMaxK));
        break;
      case RendererDesc::Headroom::overbright_2x: headroom_[s] = 0.5f; break;
      case RendererDesc::Headroom::none: headroom_[s] = 1.0f; break;
    }
  }
  if (Status st = drawLights(); !st) return st;
  // Multiply by albedo / k: (GL_DST_COLOR, GL_ZERO) for k >= 1, else the 2x
  // form (GL_DST_COLOR, GL_SRC_COLOR) with albedo / 2k, so the source stays <= 1.
  const SurfaceProgram& as = *albedo_scaled_;
  ctx_.cache.useProgram(as.program.id());
  ctx_.setViewProj(as.view_proj);
  glUniform1i(as.texture, 0);
  for (int s : ctx_.drawOrder()) {
    const float k = headroom_[s];
    ctx_.cache.setBlend({true, GL_DST_COLOR, k >= 1.f ? GLenum(GL_ZERO) : GLenum(GL_SRC_COLOR)});
    glUniform1f(as.albedo_scale, k >= 1.f ? 1.f / k : 0.5f / k);
    ctx_.bindMaterial(as, ctx_.scene.surfaces[s].material);
    ctx_.drawSurface(s);
  }
  return {};
}

Status Accumulate::drawLights() {
  const Scene& scene = ctx_.scene;
  const std::size_t nL = scene.lights.size();
  const bool clip = ctx_.desc.clip;
  // Footprints: each light's pass covers only the disc where it matters.
  ctx_.clearClipRects();
  clip_first_.assign(scene.surfaces.size() * nL, -1);
  if (clip) {
    for (std::size_t s = 0; s < scene.surfaces.size(); ++s)
      for (int l : map_lights_) {
        LightOnSurface& p = placed(int(s), l);
        glm::dvec2 lo, hi;
        if (!p.lit) continue;
        if (!footprintRect(scene.surfaces[s].quad, p.q, p.h * p.needed_u, lo, hi)) {
          p.lit = false;  // nothing of it lands on the quad
          continue;
        }
        if (lo != glm::dvec2(0) || hi != glm::dvec2(1)) clip_first_[s * nL + l] = ctx_.appendClipRect(int(s), lo, hi);
      }
  }
  // Ambient (depth LESS, writes depth), then every light added on top.
  StateCache& cache = ctx_.cache;
  const SurfaceProgram& lm = *lightmap_;
  cache.setBlend({});
  cache.setDepth({true, GL_LESS, true});
  cache.useProgram(lm.program.id());
  ctx_.setViewProj(lm.view_proj);
  glUniform1i(lm.map, 0);
  for (int s : ctx_.drawOrder()) {
    useConstantLight(glm::vec3(scene.ambient) * headroom_[s]);
    ctx_.drawSurface(s);
  }
  cache.setBlend({true, GL_ONE, GL_ONE});
  cache.setDepth({true, GL_EQUAL, false});
  glUniform3f(lm.floor, 0, 0, 0);  // the light-map program is still bound
  for (int s : ctx_.drawOrder()) {
    const float k = headroom_[s];
    cache.useProgram(lm.program.id());  // a per-pixel pass may have bound another
    drawMapLights(s, glm::vec3(k), clip);
    cache.setDepth({true, GL_EQUAL, false});
    if (Status st = drawPixelLights(s, glm::vec3(0.f), glm::vec3(k)); !st) return st;
  }
  return {};
}

double Accumulate::estimatePeakIrradiance(int surface) const {
  // E peaks at or near a light's foot point; sample those (clamped into the
  // quad) and the quad's centre. An estimate: where it is low the clamp at
  // 1/k shows, which the accuracy tests measure.
  const Scene& scene = ctx_.scene;
  const SceneFrame& now = ctx_.now;
  const std::size_t nL = scene.lights.size();
  const Quad& quad = scene.surfaces[surface].quad;
  const glm::dvec3 n = now.surfaceFrame(std::size_t(surface)).n;
  if (!scene.surfaces[surface].planar) {
    // A curved piece faces every way: each light's peak at the nearest
    // point of its bounding sphere, as if head on.
    const auto& [c, r] = now.bounds(std::size_t(surface));
    double peak = maxChannel(scene.ambient);
    for (std::size_t l = 0; l < nL; ++l) {
      const Light& light = scene.lights[l];
      const double d = std::max(glm::length(now.position(l) - c) - r, 0.0);
      peak += maxChannel(light.color) / std::max(attenuationAt(light.attenuation, d), 1e-6);
    }
    return peak;
  }
  auto irradianceAt = [&](const glm::dvec3& x) {
    glm::dvec3 e = scene.ambient;
    for (std::size_t l = 0; l < nL; ++l)
      if (placed(surface, int(l)).lit) e += lightContribution(scene.lights[l], now.position(l), x, n);
    return maxChannel(e);
  };
  double peak = irradianceAt(quad.origin + 0.5 * (quad.u + quad.v));
  for (std::size_t l = 0; l < nL; ++l)
    if (placed(surface, int(l)).lit) peak = std::max(peak, irradianceAt(nearestPointOnQuad(quad, placed(surface, int(l)).q)));
  return peak;
}

}  // namespace

Result<std::unique_ptr<MethodUnit>> makeAccumulate(FrameContext& ctx) { return makeMapLightsUnit<Accumulate>(ctx); }

}  // namespace lucent::render
