// The light-map methods (docs/architecture.md, "Methods") and `vertex`: modulate,
// accumulate, and per-vertex lighting on tessellated quads.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "platform/gl_alloc.hpp"
#include "lighting/evaluator.hpp"
#include "render/renderer_core.hpp"
#include "gl/shader.hpp"
#include "model/surface_geometry.hpp"

namespace lucent::render {

namespace {

constexpr int kVertexFixedUniforms = 8;  // view-projection, ambient, slack
constexpr int kUniformsPerLight = 4;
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

Status RendererCore::initLightMethods(const RendererDesc& desc) {
  const Caps& caps = display_.caps();
  const size_t nS = scene_.surfaces.size(), nL = scene_.lights.size();
  placed_.assign(nS * nL, {});
  can_draw_.clear();  // its answers follow the maps' size, which a rebuild may change
  // Lights are cut where they fall below now_.cutoff(), so that all of them
  // together leave out less than half a level.
  const double eps = now_.cutoff();
  headroom_.assign(nS, 1.f);
  for (size_t l = 0; l < nL; ++l)
    (scene_.lights[l].type == LightType::spot ? spot_lights_ : map_lights_).push_back(int(l));

  auto maps = LightMapCache::create(caps, desc.maps);
  if (!maps) return maps.error();
  maps_.emplace(std::move(maps.value()));
  shapes_.emplace(caps, display_.ext(), desc.shapes);
  // Every map a light will use, over its whole orbit, is made now.
  for (int l : map_lights_) {
    const Light& light = scene_.lights[l];
    const double reach = influenceRadius(light, eps);
    for (int f : sampleFrames(light)) {
      const glm::dvec3 pos = lightPositionAt(light, f);
      for (size_t s = 0; s < nS; ++s) {
        if (!scene_.surfaces[s].planar) continue;  // lit per pixel
        const LightOnSurface p = placeLight(scene_.surfaces[s], now_.surfaceFrame(s), light, pos, eps);
        // Not for a light the maps cannot draw there: it is lit per pixel.
        const Material& m = scene_.materials[scene_.surfaces[s].material];
        if (p.lit && distanceToQuad(scene_.surfaces[s].quad, pos) <= reach &&
            mapFits(p, m.base_color))
          maps_->require(p.mix, p.needed_u, p.brightness * m.base_color, p.dim);
      }
    }
  }
  // Which of them the memory budget holds, before anything is planned.
  maps_->choose();
  // The textures themselves are made on the first light-map frame, so
  // reference, unlit and vertex renders do not pay for them.

  auto lm = makeProgram({ProgramKind::lightmap});
  if (!lm) return lm.error();
  lightmap_ = std::move(lm.value());
  auto as = makeProgram({ProgramKind::albedo_scaled});
  if (!as) return as.error();
  albedo_scaled_ = std::move(as.value());

  auto rs = makeProgram({ProgramKind::resolve});
  if (!rs) return rs.error();
  resolve_ = std::move(rs.value());
  vertex_lights_per_pass_ = std::clamp(
      (caps.limits.max_vertex_uniform_vectors - kVertexFixedUniforms) / kUniformsPerLight, 1,
      kMaxLightsPerPass);

  // Tessellated copies of the quads for `vertex`; mesh pieces as they are.
  const int n = desc.tessellate > 0 ? desc.tessellate : RendererDesc::kDefaultTessellation;
  std::vector<float> v;
  tess_first_.clear();
  tess_count_.clear();
  for (const Surface& s : scene_.surfaces) {
    tess_first_.push_back(int(v.size() / kFloatsPerVertex));
    if (s.mesh) {
      appendSurfaceVertices(v, s, camera_.origin);
    } else {
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          appendQuadVertices(v, s, camera_.origin, glm::dvec2(i, j) / double(n), glm::dvec2(i + 1, j + 1) / double(n));
    }
    tess_count_.push_back(int(v.size() / kFloatsPerVertex) - tess_first_.back());
  }
  tessellated_ = genBuffer();
  cache_.bindArrayBuffer(tessellated_.id());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)),
               v.empty() ? nullptr : v.data(), GL_STATIC_DRAW);
  return {};
}

void RendererCore::placeLights() {
  const size_t nL = scene_.lights.size();
  curved_lit_.assign(scene_.surfaces.size(), false);
  for (size_t s = 0; s < scene_.surfaces.size(); ++s) {
    const Surface& surface = scene_.surfaces[s];
    for (size_t l = 0; l < nL; ++l) {
      const Light& light = scene_.lights[l];
      const glm::dvec3& pos = now_.position(l);
      LightOnSurface& p = placed_[s * nL + l];
      if (!surface.planar) {
        // No light map fits a curved piece: its lights go per pixel.
        p = {};
        const auto& [c, r] = now_.bounds(s);
        if (glm::length(pos - c) <= now_.reach(l) + r) curved_lit_[s] = true;
        continue;
      }
      p = placeLight(surface, now_.surfaceFrame(s), light, pos, now_.cutoff());
      if (p.lit && distanceToQuad(surface.quad, pos) > now_.reach(l)) p.lit = false;
    }
  }
  // An 8-bit map holds the falloff to 1/255; a light that brightness b
  // scales to the surface shows that step as b * albedo / 2 levels. Past
  // kL8MaxBrightness (a light just above its surface: b ~ c / h^2) the steps
  // would cut its tail off in visible bands, so it is drawn per pixel
  // instead (found by the stability table's h = 0.1 and 0.01 rows).
  pixel_lights_.resize(scene_.surfaces.size());
  const bool l8 = maps_ && maps_->format() == MapFormat::l8;
  // Every map this frame needs, made first: a build that runs out of memory
  // remakes all of them (smaller) or gives up on all, so no surface is
  // marked against maps that a later one's build replaced.
  if (maps_built_)
    for (size_t s = 0; s < scene_.surfaces.size() && !maps_failed_; ++s)
      if (scene_.surfaces[s].planar)
        for (int l : map_lights_)
          if (placed_[s * nL + l].lit) (void)mapFor(s, placed_[s * nL + l]);
  for (size_t s = 0; s < scene_.surfaces.size(); ++s) {
    std::vector<int>& out = pixel_lights_[s];
    if (!scene_.surfaces[s].planar) {
      out = all_lights_;
      continue;
    }
    out = spot_lights_;
    // No map for a light (the maps ran out of GPU memory): per pixel.
    for (int l : map_lights_) {
      LightOnSurface& p = placed_[s * nL + l];
      if (p.lit && maps_built_ && !mapFor(s, p)) {
        out.push_back(l);
        p.per_pixel = true;
      }
    }
    const Material& m = scene_.materials[scene_.surfaces[s].material];
    const glm::dvec3& albedo = m.base_color;
    // A light its maps cannot draw (its tail past the largest extent, or
    // too fine a peak for the map's texels): per pixel.
    for (int l : map_lights_) {
      LightOnSurface& p = placed_[s * nL + l];
      if (p.lit && !p.per_pixel && !mapCanDrawPair(s, std::size_t(l), p, albedo)) {
        out.push_back(l);
        p.per_pixel = true;
      }
    }
    if (!l8) continue;
    for (int l : map_lights_) {
      LightOnSurface& p = placed_[s * nL + l];
      const double b = maxChannel(p.brightness);
      if (p.lit && !p.per_pixel && b * maxChannel(albedo) > kL8MaxBrightness) {
        out.push_back(l);
        p.per_pixel = true;  // no map pass: drawSpotFallback draws it
      }
    }
  }
}

const std::vector<int>& RendererCore::pixelLights(int surface) const { return pixel_lights_[surface]; }

int RendererCore::lightsReaching(int surface) const {
  const size_t nL = scene_.lights.size();
  int n = 0;
  for (int l : map_lights_) n += placed_[surface * nL + l].lit && !placed_[surface * nL + l].per_pixel ? 1 : 0;
  bool spot = false;
  for (int l : pixelLights(surface)) spot = spot || placed_[surface * nL + l].lit;
  if (!scene_.surfaces[surface].planar) spot = curved_lit_[surface];
  const int spots = static_cast<int>(pixelLights(surface).size());
  return n + (spot ? (spots + lights_per_pass_ - 1) / lights_per_pass_ : 0);
}

Status RendererCore::drawSpotFallback(int surface, glm::vec3 floor, glm::vec3 scale) {
  const size_t nL = scene_.lights.size();
  bool any = false;
  for (int l : pixelLights(surface)) any = any || placed_[surface * nL + l].lit;
  if (!scene_.surfaces[surface].planar) any = curved_lit_[surface];
  if (!any) return {};
  const std::vector<int>& lights = pixelLights(surface);
  const int spots = static_cast<int>(lights.size());
  for (int first = 0; first < spots; first += lights_per_pass_) {
    auto p = program({ProgramKind::spot_pass, std::min(lights_per_pass_, spots - first)});
    if (!p) return p.error();
    cache_.useProgram((*p)->program.id());
    setViewProj((*p)->view_proj);
    glUniform3f((*p)->ambient, 0.f, 0.f, 0.f);
    glUniform3fv((*p)->floor, 1, glm::value_ptr(floor));
    glUniform3fv((*p)->scale, 1, glm::value_ptr(scale));
    setLightUniforms(**p, lights.data() + first);
    drawSurface(surface);
    ++fallback_passes_;
  }
  return {};
}

void RendererCore::ensureLightBuffer() {
  // Made on the first accumulate frame: 8 bytes a pixel other methods need not hold.
  if (light_buffer_tried_) return;
  light_buffer_tried_ = true;
  if (desc_.light_buffer && display_.caps().half_float_target && !target_.usesPbuffer()) {
    // The light buffer shares the frame's depth so its passes test GL_EQUAL.
    light_texture_ = genTexture();
    cache_.bindNewTexture(0, light_texture_.id());
    setTextureSampling(GL_NEAREST, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, target_.width(), target_.height(), 0, GL_RGBA,
                 GL_HALF_FLOAT_OES, nullptr);
    light_fbo_ = genFramebuffer();
    cache_.bindNewFramebuffer(light_fbo_.id());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, light_texture_.id(), 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              target_.depthRenderbuffer());
    const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    cache_.bindFramebuffer(target_.framebuffer());
    if (const GLenum e = allocationError(GlAlloc::light_buffer); e != GL_NO_ERROR || !complete) {
      warnings_.push_back("accumulate: no half-float light buffer (" +
                          (e != GL_NO_ERROR ? glErrorString(e) : std::string("incomplete")) +
                          "); summing in the 8-bit framebuffer with headroom");
      light_fbo_.reset();
      light_texture_.reset();
    } else {
      cache_.setLightTarget(light_fbo_.id());
    }
  }
}

Status RendererCore::ensureLightMaps() {
  if (maps_built_) return {};
  maps_built_ = true;
  buildLightMaps();
  return {};
}

bool RendererCore::buildLightMaps() {
  // Out of GPU memory even at the smallest size: the lights the maps would
  // draw go per pixel (placeLights, and the planner without maps).
  const Status st = maps_->build(cache_);
  for (size_t i = map_notes_; i < maps_->notes().size(); ++i) warnings_.push_back(maps_->notes()[i]);
  map_notes_ = maps_->notes().size();
  if (!st && !maps_failed_) {
    maps_failed_ = true;
    warnings_.push_back(st.error().message + "; the lights it was for are drawn per pixel");
  }
  return st.ok();
}

Status RendererCore::renderModulate() {
  if (Status st = ensureLightMaps(); !st) return st;
  placeLights();
  // Base pass at full albedo.
  cache_.setBlend({});
  cache_.setDepth({true, GL_LESS, true});
  drawSurfaces(unlit_);

  // Each light multiplies: dst = dst * src.
  cache_.setBlend({true, GL_ZERO, GL_SRC_COLOR});
  cache_.setDepth({true, GL_EQUAL, false});
  for (int s : draw_order_) {
    const int n = lightsReaching(s);
    // Dynamic range compression: with n factors, a floor f = ambient^(1/n)
    // keeps unlit areas at exactly ambient, and a light alone at a pixel is
    // scaled by 1/f^(n-1) so that there f^(n-1) * (f + I') = ambient + I.
    // Exact where at most one light reaches a pixel, up to the clamp at 1
    // (which comes sooner as n grows); overlaps multiply instead of adding.
    glm::vec3 floor, scale(1.f);
    for (int c = 0; c < 3; ++c) {
      const double a = scene_.ambient[c];
      const double f = n > 0 ? std::pow(a, 1.0 / n) : a;
      floor[c] = float(f);
      if (n > 1) scale[c] = float(1.0 / std::pow(std::max(f, 1e-3), n - 1));
    }
    cache_.useProgram(lightmap_.program.id());
    setViewProj(lightmap_.view_proj);
    glUniform1i(lightmap_.map, 0);
    if (n == 0) {
      if (floor == glm::vec3(1.f)) continue;  // multiplying by 1
      useConstantLight(floor);
      drawSurface(s);
      continue;
    }
    glUniform3fv(lightmap_.floor, 1, glm::value_ptr(floor));
    drawMapLights(s, scale, false);
    if (Status st = drawSpotFallback(s, floor, scale); !st) return st;
  }
  return {};
}

double RendererCore::estimatePeakIrradiance(int surface) const {
  // E peaks at or near a light's foot point; sample those (clamped into the
  // quad) and the quad's centre. An estimate: where it is low the clamp at
  // 1/k shows, which the accuracy tests measure.
  const size_t nL = scene_.lights.size();
  const Quad& quad = scene_.surfaces[surface].quad;
  const glm::dvec3 n = now_.surfaceFrame(size_t(surface)).n;
  if (!scene_.surfaces[surface].planar) {
    // A curved piece faces every way: each light's peak at the nearest
    // point of its bounding sphere, as if head on.
    const auto& [c, r] = now_.bounds(size_t(surface));
    double peak = maxChannel(scene_.ambient);
    for (size_t l = 0; l < nL; ++l) {
      const Light& light = scene_.lights[l];
      const double d = std::max(glm::length(now_.position(l) - c) - r, 0.0);
      const glm::dvec3 k = light.attenuation;
      peak += maxChannel(light.color) / std::max(attenuationAt(k, d), 1e-6);
    }
    return peak;
  }
  auto irradianceAt = [&](const glm::dvec3& x) {
    glm::dvec3 e = scene_.ambient;
    for (size_t l = 0; l < nL; ++l)
      if (placed_[surface * nL + l].lit)
        e += lightContribution(scene_.lights[l], now_.position(l), x, n);
    return maxChannel(e);
  };
  double peak = irradianceAt(quad.origin + 0.5 * (quad.u + quad.v));
  for (size_t l = 0; l < nL; ++l)
    if (placed_[surface * nL + l].lit) peak = std::max(peak, irradianceAt(nearestPointOnQuad(quad, placed_[surface * nL + l].q)));
  return peak;
}

Status RendererCore::renderAccumulate() {
  if (Status st = ensureLightMaps(); !st) return st;
  ensureLightBuffer();
  placeLights();
  if (light_fbo_) {
    // Sum ambient and lights in the half-float light buffer, then multiply by
    // albedo into the frame: no 8-bit rounding per light pass.
    std::fill(headroom_.begin(), headroom_.end(), 1.f);
    cache_.bindFramebuffer(light_fbo_.id());
    glClearColor(0.f, 0.f, 0.f, 0.f);
    glClear(GL_COLOR_BUFFER_BIT);  // depth is shared and already cleared
    if (Status st = drawAccumulatedLights(); !st) return st;
    cache_.bindFramebuffer(target_.framebuffer());
    cache_.setBlend({});
    cache_.setDepth({true, GL_EQUAL, false});
    cache_.useProgram(resolve_.program.id());
    setViewProj(resolve_.view_proj);
    glUniform1i(resolve_.texture, 0);
    glUniform1i(resolve_.light_texture, 1);
    glUniform2f(resolve_.inv_size, 1.f / target_.width(), 1.f / target_.height());
    cache_.bindTexture(1, light_texture_.id());
    drawSurfaces(resolve_);
    return {};
  }
  // 8-bit: each surface stores k * E in the framebuffer; the final multiply
  // by albedo / k undoes it. headroom_[s] holds this frame's k per surface.
  constexpr double kMargin = 1.1, kMinK = 0.5, kMaxK = 16;
  for (size_t s = 0; s < scene_.surfaces.size(); ++s) {
    switch (desc_.headroom) {
      case RendererDesc::Headroom::adaptive:
        headroom_[s] = float(std::clamp(1.0 / (kMargin * estimatePeakIrradiance(int(s))), kMinK, kMaxK));
        break;
      case RendererDesc::Headroom::overbright_2x: headroom_[s] = 0.5f; break;
      case RendererDesc::Headroom::none: headroom_[s] = 1.0f; break;
    }
  }
  if (Status st = drawAccumulatedLights(); !st) return st;
  // Multiply by albedo / k: (GL_DST_COLOR, GL_ZERO) for k >= 1, else the 2x
  // form (GL_DST_COLOR, GL_SRC_COLOR) with albedo / 2k, so the source stays <= 1.
  cache_.useProgram(albedo_scaled_.program.id());
  setViewProj(albedo_scaled_.view_proj);
  glUniform1i(albedo_scaled_.texture, 0);
  for (int s : draw_order_) {
    const float k = headroom_[s];
    cache_.setBlend({true, GL_DST_COLOR, k >= 1.f ? GLenum(GL_ZERO) : GLenum(GL_SRC_COLOR)});
    glUniform1f(albedo_scaled_.albedo_scale, k >= 1.f ? 1.f / k : 0.5f / k);
    bindMaterial(albedo_scaled_, scene_.surfaces[s].material);
    drawSurface(s);
  }
  return {};
}

Status RendererCore::drawAccumulatedLights() {
  // Footprints: each light's pass covers only the disc where it matters.
  const size_t nL = scene_.lights.size();
  clip_rects_.clear();
  clip_first_.assign(scene_.surfaces.size() * nL, -1);
  if (desc_.clip) {
    for (size_t s = 0; s < scene_.surfaces.size(); ++s)
      for (int l : map_lights_) {
        const LightOnSurface& p = placed_[s * nL + l];
        glm::dvec2 lo, hi;
        if (!p.lit) continue;
        if (!footprintRect(scene_.surfaces[s].quad, p.q, p.h * p.needed_u, lo, hi)) {
          placed_[s * nL + l].lit = false;  // nothing of it lands on the quad
          continue;
        }
        if (lo != glm::dvec2(0) || hi != glm::dvec2(1)) clip_first_[s * nL + l] = appendClipRect(int(s), lo, hi);
      }
  }
  // Ambient (depth LESS, writes depth), then every light added on top.
  cache_.setBlend({});
  cache_.setDepth({true, GL_LESS, true});
  cache_.useProgram(lightmap_.program.id());
  setViewProj(lightmap_.view_proj);
  glUniform1i(lightmap_.map, 0);
  for (int s : draw_order_) {
    useConstantLight(glm::vec3(scene_.ambient) * headroom_[s]);
    drawSurface(s);
  }
  cache_.setBlend({true, GL_ONE, GL_ONE});
  cache_.setDepth({true, GL_EQUAL, false});
  for (int s : draw_order_) {
    const float k = headroom_[s];
    cache_.useProgram(lightmap_.program.id());
    glUniform3f(lightmap_.floor, 0, 0, 0);
    drawMapLights(s, glm::vec3(k), desc_.clip);
    cache_.setDepth({true, GL_EQUAL, false});
    if (Status st = drawSpotFallback(s, glm::vec3(0.f), glm::vec3(k)); !st) return st;
  }
  return {};
}

void RendererCore::useConstantLight(glm::vec3 value) {
  // The light-map program with no map: floor only (white texture, colour 0).
  cache_.useProgram(lightmap_.program.id());
  cache_.bindTexture(0, white_.id());
  glUniform4f(lightmap_.texgen_s, 0, 0, 0, 0.5f);
  glUniform4f(lightmap_.texgen_t, 0, 0, 0, 0.5f);
  glUniform3f(lightmap_.color, 0, 0, 0);
  glUniform3fv(lightmap_.floor, 1, glm::value_ptr(value));
}

void RendererCore::drawMapLights(int s, glm::vec3 scale, bool clip) {
  // One pass per map light reaching surface s: texgen and c / D0 * scale.
  const size_t nL = scene_.lights.size();
  for (int l : map_lights_) {
    const LightOnSurface& p = placed_[s * nL + l];
    if (!p.lit || p.per_pixel) continue;
    const LightMapCache::Entry* map = mapFor(s, p);
    if (!map) continue;  // the GL could not make its map: this light is skipped
    const TexgenMatrix tg = lightTexgen(now_.surfaceFrame(s), p, fittedExtent(int(s), int(l), p, *map));
    cache_.useProgram(lightmap_.program.id());
    cache_.bindTexture(0, map->texture.id());
    glUniform4fv(lightmap_.texgen_s, 1, glm::value_ptr(camera_.rowToGpu(tg.row_s)));
    glUniform4fv(lightmap_.texgen_t, 1, glm::value_ptr(camera_.rowToGpu(tg.row_t)));
    const glm::vec3 color = glm::vec3(p.brightness) * scale;
    glUniform3fv(lightmap_.color, 1, glm::value_ptr(color));
    cache_.setDepth({true, GL_EQUAL, false});
    drawClipRect(clip ? clip_first_[s * nL + l] : -1, s);
  }
  cache_.setScissor({});
}

int RendererCore::appendClipRect(int surface, glm::dvec2 lo, glm::dvec2 hi) {
  const Surface& s = scene_.surfaces[surface];
  if (s.mesh) return -1;
  // The box of the rectangle's projected corners holds its projection where
  // every corner is in front of the eye (w > 0).
  const double w = target_.width(), h = target_.height();
  glm::dvec2 box_lo(w, h), box_hi(0.0);
  for (const glm::dvec2& ab : {lo, glm::dvec2(hi.x, lo.y), glm::dvec2(lo.x, hi.y), hi}) {
    const glm::dvec4 c = camera_.view_proj * glm::dvec4(s.quad.origin + ab.x * s.quad.u + ab.y * s.quad.v, 1.0);
    if (!(c.w > 1e-9 * std::abs(c.z) && c.w > 0)) return -1;
    const glm::dvec2 px((c.x / c.w * 0.5 + 0.5) * w, (c.y / c.w * 0.5 + 0.5) * h);
    box_lo = glm::min(box_lo, px), box_hi = glm::max(box_hi, px);
  }
  // A pixel is drawn where its centre is inside: a pixel's margin for rounding.
  const int x0 = int(std::clamp(std::floor(box_lo.x) - 1, 0.0, w)), y0 = int(std::clamp(std::floor(box_lo.y) - 1, 0.0, h));
  const int x1 = int(std::clamp(std::ceil(box_hi.x) + 1, 0.0, w)), y1 = int(std::clamp(std::ceil(box_hi.y) + 1, 0.0, h));
  clip_rects_.push_back({true, x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0)});
  return int(clip_rects_.size()) - 1;
}

void RendererCore::drawClipRect(int rect, int surface) {
  // Left on for the next clipped pass (one glScissor each, not two toggles);
  // the loops turn it off after their last pass, and beginFrame before its clear.
  cache_.setScissor(rect < 0 ? ScissorState{} : clip_rects_[rect]);
  drawSurface(surface);
}

double RendererCore::fittedExtent(int s, int l, const LightOnSurface& p, const LightMapCache::Entry& map) {
  FitMemo& m = fits_[std::uint64_t(s) * scene_.lights.size() + std::uint64_t(l)];
  if (m.needed_u != p.needed_u || m.mix.wc != p.mix.wc || m.mix.wl != p.mix.wl || m.mix.wq != p.mix.wq) {
    m.mix = p.mix;
    m.needed_u = p.needed_u;
    m.a = latticeFit(p.mix, map.mix, p.needed_u);
  }
  return map.u / m.a;
}

bool RendererCore::mapCanDrawPair(std::size_t s, std::size_t l, const LightOnSurface& p, const glm::dvec3& albedo) {
  CanDrawMemo& m = can_draw_[std::uint64_t(s) * scene_.lights.size() + l];
  const glm::dvec3 b = p.brightness * albedo;
  if (m.wc != p.mix.wc || m.wl != p.mix.wl || m.u != p.needed_u || m.b != b)
    m = {p.mix.wc, p.mix.wl, p.needed_u, b,
         mapFits(p, albedo) && maps_->admit(p.mix, p.needed_u, b, p.dim)};
  return m.ok;
}

bool RendererCore::mapFits(const LightOnSurface& p, const glm::dvec3& albedo) const {
  return maxChannel(p.brightness) <= kMaxMapColor &&
         mapCanDraw(p.mix, p.needed_u, p.brightness * albedo, maps_->size(), maps_->desc().max_u,
                    kMapPixelLevels, maps_->desc().lattice_steps, nullptr, p.dim);
}

const LightMapCache::Entry* RendererCore::mapFor(std::size_t s, const LightOnSurface& p) {
  if (maps_failed_) return nullptr;
  // Uses are keyed by what the surface shows: c / D0 times its albedo.
  const glm::dvec3 b = p.brightness * scene_.materials[scene_.surfaces[s].material].base_color;
  const LightMapCache::Entry* map = maps_->lookup(p.mix, p.needed_u, b, p.dim);
  if (map) return map;
  // A mix the orbit samples missed: make its map now (once), if it fits
  // the budget.
  if (!maps_->admit(p.mix, p.needed_u, b, p.dim) || !buildLightMaps()) return nullptr;
  return maps_->lookup(p.mix, p.needed_u, b, p.dim);
}

Status RendererCore::renderVertex() {
  bindGeometry(tessellated_.id());
  Status st = drawLitPasses(ProgramKind::vertex, vertex_lights_per_pass_);
  bindGeometry(vertices_.id());
  return st;
}

}  // namespace lucent::render
