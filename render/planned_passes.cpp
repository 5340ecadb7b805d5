// The planned methods (docs/architecture.md, "Methods" and "The pass planner"): multi, merged and auto draw
// what the planner says, per surface: a base pass (the merged texture, or
// albedo x ambient), then light passes of up to K lights each, clipped to
// their footprints, added on top.
#include <algorithm>
#include <cstring>

#include <glm/gtc/type_ptr.hpp>

#include "platform/gl_alloc.hpp"
#include "render/renderer_core.hpp"

namespace lucent::render {

namespace {

void hashBytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;  // FNV-1a
}
template <typename T>
void hashValue(std::uint64_t& h, const T& v) {
  hashBytes(h, &v, sizeof v);
}

}  // namespace

std::uint64_t RendererCore::mergeSignature(int s, const Plan& plan, const PlannedPass& pass) const {
  // Everything a merged texture depends on: a change in any re-merges it.
  std::uint64_t h = 1469598103934665603ull;
  const Surface& surface = scene_.surfaces[s];
  hashValue(h, scene_.ambient);
  hashValue(h, surface.quad);
  for (int k = 0; k < pass.count; ++k) {
    const PlannedLight& pl = plan.lights[pass.first + k];
    const Light& l = scene_.lights[pl.light];
    hashValue(h, pl.light);
    hashValue(h, pl.weight);
    hashValue(h, now_.position(size_t(pl.light)));
    hashValue(h, l.color);
    hashValue(h, l.attenuation);
    hashValue(h, l.type);
    hashValue(h, l.direction);
    hashValue(h, l.cutoff_deg);
    hashValue(h, l.exponent);
  }
  return h;
}

void RendererCore::setPlannedLightUniforms(const SurfaceProgram& p, const Plan& plan, int first) {
  for (int k = 0; k < p.light_count; ++k) {
    planned_lights_[k] = plan.lights[first + k].light;
    planned_weights_[k] = plan.lights[first + k].weight;
  }
  setLightUniforms(p, planned_lights_.data(), planned_weights_.data());
}

Status RendererCore::ensureMergeScratch(int width, int height) {
  MergeScratch& t = merge_scratch_;
  if (t.texture && t.width >= width && t.height >= height) return {};
  const int w = std::max(width, t.width), h = std::max(height, t.height);
  merged_bytes_ -= t.bytes;
  t = {};
  t.texture = genTexture();
  cache_.bindNewTexture(0, t.texture.id());
  setTextureSampling(GL_NEAREST, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  t.fbo = genFramebuffer();
  cache_.bindNewFramebuffer(t.fbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture.id(), 0);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  cache_.bindFramebuffer(target_.framebuffer());
  if (GLenum e = allocationError(GlAlloc::merged); e != GL_NO_ERROR || !complete) {
    t = {};
    merge_alloc_failed_ = true;
    return platformError("cannot make a " + std::to_string(w) + "x" + std::to_string(h) +
                         " merge target (" + glErrorString(e) + ")");
  }
  t.width = w, t.height = h;
  t.bytes = std::size_t(w) * h * 4;
  merged_bytes_ += t.bytes;
  return {};
}

Status RendererCore::mergeSurface(int s, const Plan& plan, const PlannedPass& pass) {
  const SurfacePlan& sp = plan.surfaces[s];
  MergedTexture& m = merged_[s];
  const std::uint64_t sig = mergeSignature(s, plan, pass);
  if (m.valid && m.signature == sig && m.width == sp.merged_width && m.height == sp.merged_height)
    return {};
  // albedo x E is a final colour: RGBA8 over the headroom holds it to a
  // level (its filtering must see values past 1, so not clamped at 1). E
  // alone, which the draw multiplies by a texture, goes to RGBA16F where it
  // can.
  const bool half = merged_half_ && !sp.merged_albedo;
  if (!m.texture || m.width != sp.merged_width || m.height != sp.merged_height || m.albedo != sp.merged_albedo ||
      m.half != half) {
    merged_bytes_ -= m.bytes;
    m = {};
    m.texture = genTexture();
    m.width = sp.merged_width;
    m.height = sp.merged_height;
    m.albedo = sp.merged_albedo;
    m.half = half;
    cache_.bindNewTexture(0, m.texture.id());
    setTextureSampling(GL_LINEAR, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, m.width, m.height, 0, GL_RGBA,
                 half ? GLenum(GL_HALF_FLOAT_OES) : GLenum(GL_UNSIGNED_BYTE), nullptr);
    if (half) {
      // Copying out of a float framebuffer is not GLES2 core: render in place.
      m.fbo = genFramebuffer();
      cache_.bindNewFramebuffer(m.fbo.id());
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m.texture.id(), 0);
    }
    const bool complete = !half || glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    if (GLenum e = allocationError(GlAlloc::merged); e != GL_NO_ERROR || !complete) {
      cache_.bindFramebuffer(target_.framebuffer());
      m = {};
      merge_alloc_failed_ = true;
      return platformError(std::string("cannot make a ") + std::to_string(sp.merged_width) + "x" +
                           std::to_string(sp.merged_height) + " merged texture (" + glErrorString(e) + ")");
    }
    m.bytes = std::size_t(m.width) * m.height * (half ? 8 : 4);
    merged_bytes_ += m.bytes;
  }
  m.headroom_8 = float(std::clamp(sp.merged_peak, 1.0, double(RendererDesc::kMergedHeadroom8)));
  // 8-bit merges render into one shared scratch target and are copied out:
  // llvmpipe samples a texture that has been a render target markedly slower
  // (measured: merged / unlit 1.44 against 1.12 on goal_room_static).
  if (!half)
    if (Status st = ensureMergeScratch(m.width, m.height); !st) {
      merged_bytes_ -= m.bytes;  // the texture is no use without it
      m = {};
      return st;
    }
  // albedo x E, or E (over the headroom in 8-bit), per texel exactly as the
  // reference computes it per pixel, in chunks of its lights per pass.
  const bool recording = cache_.recording();
  cache_.setRecording(false);  // a merge is not a frame pass (nor counted as one)
  cache_.bindFramebuffer(half ? m.fbo.id() : merge_scratch_.fbo.id());
  cache_.viewport(0, 0, m.width, m.height);
  cache_.setDepth({false, GL_LESS, false});
  bindGeometry(quads_.id());
  for (int first = 0; first < pass.count; first += lights_per_pass_) {
    const int n = std::min(lights_per_pass_, pass.count - first);
    auto p = program({m.albedo ? ProgramKind::merge_albedo : ProgramKind::merge_irradiance, n});
    if (!p) return p.error();
    cache_.setBlend(first == 0 ? BlendState{} : BlendState{true, GL_ONE, GL_ONE});
    cache_.useProgram((*p)->program.id());
    const glm::vec3 amb = first == 0 ? glm::vec3(scene_.ambient) : glm::vec3(0);
    glUniform3fv((*p)->ambient, 1, glm::value_ptr(amb));
    const Quad& quad = scene_.surfaces[s].quad;
    glUniform2f((*p)->border, 1.f / float(m.width - 2), 1.f / float(m.height - 2));
    glUniform3fv((*p)->edge_u, 1, glm::value_ptr(glm::vec3(quad.u)));
    glUniform3fv((*p)->edge_v, 1, glm::value_ptr(glm::vec3(quad.v)));
    glUniform2f((*p)->uv_scale, float(scene_.surfaces[s].uv_scale.x), float(scene_.surfaces[s].uv_scale.y));
    const float k = 1.f / m.headroom();
    if (m.albedo) {
      glUniform1i((*p)->texture, 0);
      glUniform1f((*p)->out_scale, k);
      bindMaterial(**p, scene_.surfaces[s].material);
    } else {
      glUniform3f((*p)->floor, 0.f, 0.f, 0.f);
      glUniform3f((*p)->scale, k, k, k);
    }
    setPlannedLightUniforms(**p, plan, pass.first + first);
    drawQuad(s);
  }
  if (!half) {
    cache_.bindTexture(0, m.texture.id());
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, m.width, m.height);
  }
  m.signature = sig;
  m.valid = true;
  ++merges_;
  cache_.bindFramebuffer(target_.framebuffer());
  cache_.viewport(0, 0, target_.width(), target_.height());
  bindGeometry(vertices_.id());
  cache_.setRecording(recording);
  return {};
}

void RendererCore::bindCookies(const SurfaceProgram& p, const Plan& plan, const PlannedPass& pass,
                               int first_unit) {
  if (pass.spots == 0) return;
  const int size = shapes_->desc().cookie_size;
  for (int j = 0; j < pass.spots; ++j) {
    const int l = plan.lights[pass.first + j].light;
    const Light& light = scene_.lights[l];
    const glm::mat4 m(spotProjector(light, now_.position(size_t(l)) - camera_.origin, size));
    std::memcpy(&projectors_[16 * j], glm::value_ptr(m), 16 * sizeof(float));
    const LightShapeCache::Shape* cookie = shapes_->cookie(light, cache_);  // made by ensureShapes
    cache_.bindTexture(first_unit + j, cookie ? cookie->texture.id() : white_.id());
  }
  glUniformMatrix4fv(p.projector, pass.spots, GL_FALSE, projectors_.data());
}

bool RendererCore::ensureShapes(const Plan& plan) {
  for (const PlannedPass& pass : plan.passes) {
    if (pass.method != Method::multi && pass.method != Method::radial && pass.method != Method::volume) continue;
    for (int k = 0; k < pass.count; ++k) {
      const Light& light = scene_.lights[plan.lights[pass.first + k].light];
      if (k < pass.spots && !shapes_->cookie(light, cache_)) return false;
      if (pass.method == Method::multi) continue;
      const double R = plan.light_extent[plan.lights[pass.first + k].light];
      if (!(pass.method == Method::radial
                ? shapes_->radial(light.attenuation, R, cache_)
                : shapes_->volume(light.attenuation, volumeExtent(R, shapes_->desc().volume_size), cache_)))
        return false;
    }
  }
  return true;
}

Status RendererCore::setupPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient) {
  switch (pass.method) {
    case Method::multi: return setupMultiPass(s, plan, pass, with_ambient);
    case Method::radial:
    case Method::volume: return setupRadialPass(s, plan, pass, with_ambient);
    default: return setupReferencePass(s, plan, pass, with_ambient);
  }
}

Status RendererCore::setupRadialPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient) {
  const bool volume = pass.method == Method::volume;
  auto p = program({volume ? ProgramKind::volume : ProgramKind::radial, pass.count, pass.spots, desc_.lambert_per_vertex});
  if (!p) return p.error();
  const SurfaceProgram& prog = **p;
  cache_.useProgram(prog.program.id());
  setViewProj(prog.view_proj);
  const glm::vec3 ambient = with_ambient ? glm::vec3(scene_.ambient) : glm::vec3(0);
  glUniform3fv(prog.ambient, 1, glm::value_ptr(ambient));
  glUniform1i(prog.texture, 0);
  for (int k = 0; k < pass.count; ++k) {
    const PlannedLight& pl = plan.lights[pass.first + k];
    const Light& light = scene_.lights[pl.light];
    const double R = volume ? volumeExtent(plan.light_extent[pl.light], shapes_->desc().volume_size)
                            : plan.light_extent[pl.light];
    const LightShapeCache::Shape* shape =
        volume ? shapes_->volume(light.attenuation, R, cache_) : shapes_->radial(light.attenuation, R, cache_);
    const glm::dvec3& pos = now_.position(size_t(pl.light));
    const glm::vec4 rel(camera_.toGpu(pos), float(1.0 / (volume ? 2 * R : R)));
    std::memcpy(&light_rel_[4 * k], glm::value_ptr(rel), 4 * sizeof(float));
    const glm::vec3 color = shape ? glm::vec3(light.color * (double(pl.weight) * shape->scale)) : glm::vec3(0);
    std::memcpy(&multi_colors_[3 * k], glm::value_ptr(color), 3 * sizeof(float));
    const GLuint id = shape ? shape->texture.id() : 0;
    if (volume)
      cache_.bindTexture3D(1 + k, id);
    else
      cache_.bindTexture(1 + k, shape ? id : white_.id());
  }
  glUniform4fv(prog.light_rel, pass.count, light_rel_.data());
  glUniform3fv(prog.colors, pass.count, multi_colors_.data());
  bindCookies(prog, plan, pass, 1 + pass.count);
  bindMaterial(prog, scene_.surfaces[s].material);
  return {};
}

Status RendererCore::setupMultiPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient) {
  auto p = program({ProgramKind::multi, pass.count, pass.spots});
  if (!p) return p.error();
  const SurfaceProgram& prog = **p;
  const Surface& surface = scene_.surfaces[s];
  cache_.useProgram(prog.program.id());
  bindCookies(prog, plan, pass, 1 + pass.count);
  setViewProj(prog.view_proj);
  const glm::vec3 ambient = with_ambient ? glm::vec3(scene_.ambient) : glm::vec3(0);
  glUniform3fv(prog.ambient, 1, glm::value_ptr(ambient));
  glUniform1i(prog.texture, 0);
  bindMaterial(prog, surface.material);
  for (int k = 0; k < pass.count; ++k) {
    const PlannedLight& pl = plan.lights[pass.first + k];
    const LightOnSurface& placed = planned_placed_[pass.first + k];  // placed by renderPlanned
    const LightMapCache::Entry* map = placed.lit ? mapFor(std::size_t(s), placed) : nullptr;
    const glm::vec3 color = map ? glm::vec3(placed.brightness * double(pl.weight)) : glm::vec3(0);
    const TexgenMatrix tg = map ? lightTexgen(now_.surfaceFrame(size_t(s)), placed, fittedExtent(s, pl.light, placed, *map)) : TexgenMatrix{};
    std::memcpy(&multi_texgen_[8 * k], glm::value_ptr(camera_.rowToGpu(tg.row_s)), 4 * sizeof(float));
    std::memcpy(&multi_texgen_[8 * k + 4], glm::value_ptr(camera_.rowToGpu(tg.row_t)), 4 * sizeof(float));
    std::memcpy(&multi_colors_[3 * k], glm::value_ptr(color), 3 * sizeof(float));
    cache_.bindTexture(1 + k, map ? map->texture.id() : white_.id());
  }
  glUniform4fv(prog.texgen, 2 * pass.count, multi_texgen_.data());
  glUniform3fv(prog.colors, pass.count, multi_colors_.data());
  return {};
}

Status RendererCore::setupReferencePass(int s, const Plan& plan, const PlannedPass& pass,
                                    bool with_ambient) {
  auto p = program({ProgramKind::reference, pass.count});
  if (!p) return p.error();
  cache_.useProgram((*p)->program.id());
  setViewProj((*p)->view_proj);
  const glm::vec3 ambient = with_ambient ? glm::vec3(scene_.ambient) : glm::vec3(0);
  glUniform3fv((*p)->ambient, 1, glm::value_ptr(ambient));
  glUniform1i((*p)->texture, 0);
  bindMaterial(**p, scene_.surfaces[s].material);
  setPlannedLightUniforms(**p, plan, pass.first);
  return {};
}

Planner& RendererCore::plannerFor(Method method) {
  std::optional<Planner>& planner = planners_[method];
  if (!planner) {
    PlanDesc d;
    d.method = method;
    d.budget = desc_.budget;
    d.lights_per_pass = desc_.lights_per_pass;
    d.reference_lights_per_pass = lights_per_pass_;
    d.width = target_.width();
    d.height = target_.height();
    d.merge_budget_bytes = desc_.merge_budget_bytes;
    d.merged_texel_bytes = merged_half_ ? 8 : 4;
    d.clip = desc_.clip;
    d.merged_texels_per_height = desc_.merged_texels_per_height;
    d.error_target = desc_.error_target;
    d.lattice_steps = maps_->desc().lattice_steps;
    d.l8_maps = maps_->format() == MapFormat::l8;
    d.map_size = maps_->size();
    d.map_max_u = maps_->desc().max_u;
    d.map_admits = [this](const Mix& mix, double u, const glm::dvec3& b, double dim) {
      return maps_->admit(mix, u, b, dim);
    };
    d.maps = !maps_failed_;
    d.shapes = !shapes_failed_;
    d.volumes = shapes_->volumesAvailable() && (desc_.volumes || method == Method::volume);
    d.table_size = shapes_->desc().table_size;
    d.cookie_size = shapes_->desc().cookie_size;
    d.volume_size = shapes_->desc().volume_size;
    planner.emplace(scene_, d);
    for (size_t s = 0; s < merge_forbidden_.size(); ++s)
      if (merge_forbidden_[s]) planner->forbidMerge(int(s));
  }
  return *planner;
}

Result<bool> RendererCore::preparePlanned(Method method, const Plan& plan) {
  // Light maps only once a multi pass needs them (merged-only frames don't).
  if (std::any_of(plan.passes.begin(), plan.passes.end(), [](const PlannedPass& p) { return p.method == Method::multi; })) {
    if (Status st = ensureLightMaps(); !st) return st.error();
    // Each multi light placed once, and every map the passes read made
    // before any is bound: a build that runs out of memory remakes them all
    // (smaller), or fails.
    planned_placed_.resize(plan.lights.size());
    for (size_t s = 0; s < plan.surfaces.size(); ++s) {
      const SurfacePlan& sp = plan.surfaces[s];
      for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
        const PlannedPass& pass = plan.passes[i];
        if (pass.method != Method::multi) continue;
        for (int k = pass.first; k < pass.first + pass.count; ++k) {
          const int l = plan.lights[k].light;
          LightOnSurface& placed = planned_placed_[k];
          placed = placeLight(scene_.surfaces[s], now_.surfaceFrame(s), scene_.lights[l], now_.position(size_t(l)),
                              now_.cutoff());
          if (placed.lit) (void)mapFor(s, placed);
        }
      }
    }
    if (maps_failed_ && planners_[method]->desc().maps) {
      // No maps after all (out of GPU memory): plan again without them.
      planners_[method].reset();
      return false;
    }
  }
  if (!shapes_failed_ && !ensureShapes(plan)) {
    // Out of GPU memory for a cookie, table or volume: those lights per pixel.
    shapes_failed_ = true;
    warnings_.push_back("GL_OUT_OF_MEMORY creating a spot cookie or falloff table; spots and curved pieces are drawn per pixel");
    for (auto& [m, p] : planners_) p.reset();
    return false;
  }
  const size_t nS = scene_.surfaces.size();
  // Merges first (they switch framebuffers).
  for (size_t s = 0; s < nS; ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    if (sp.method != Method::merged) continue;
    merge_alloc_failed_ = false;
    if (Status st = mergeSurface(int(s), plan, plan.passes[sp.first_pass]); !st) {
      if (!merge_alloc_failed_) return st.error();
      // Out of GPU memory for its texture: this surface is not merged again
      // (multi or per pixel instead), and the frame is planned anew.
      warnings_.push_back("surface " + std::to_string(s) + ": " + st.error().message + "; drawn unmerged");
      merge_forbidden_.resize(nS, 0);
      merge_forbidden_[s] = 1;  // for every planner, now and made later
      for (auto& [m, p] : planners_)
        if (p) p->forbidMerge(int(s));
      return false;
    }
  }
  return true;
}

Status RendererCore::renderPlanned(Method method) {
  // A GL allocation that fails (the maps, a shape, a merged texture) takes
  // away what failed, and the frame is planned again. Each can fail once
  // (the maps and shapes as a whole, a merge per surface), so this ends.
  const Plan* planned = nullptr;
  for (;;) {
    planned = &plannerFor(method).update(now_);
    last_plan_ = planned;
    Result<bool> ready = preparePlanned(method, *planned);
    if (!ready) return ready.error();
    if (*ready) break;
  }
  const Plan& plan = *planned;
  const size_t nS = scene_.surfaces.size();
  if (merges_ == 0 && merge_scratch_.texture) {
    // Static merges are done: give the shared target back until one re-merges.
    merged_bytes_ -= merge_scratch_.bytes;
    merge_scratch_ = {};
  }
  clip_rects_.clear();
  clip_first_.assign(plan.passes.size(), -1);
  for (size_t s = 0; s < nS; ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
      const PlannedPass& pass = plan.passes[i];
      if (pass.method != Method::merged && pass.clipped())
        clip_first_[i] = appendClipRect(int(s), pass.lo, pass.hi);
    }
  }
  // A surface's first multi pass becomes its base pass (ambient + its lights
  // in one pass) when it covers at least half the surface anyway.
  folded_.assign(nS, -1);
  for (size_t s = 0; s < nS; ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    if (sp.method == Method::merged || sp.pass_count == 0) continue;
    const PlannedPass& first = plan.passes[sp.first_pass];
    const glm::dvec2 extent = first.hi - first.lo;
    if (first.method != Method::merged && extent.x * extent.y >= kFoldArea)
      folded_[s] = sp.first_pass;
  }

  if (Status st = drawPlannedBase(plan); !st) return st;
  return drawPlannedLights(plan);
}

Status RendererCore::drawPlannedBase(const Plan& plan) {
  // Base passes: albedo x merged irradiance, else albedo x ambient (and
  // maybe lights).
  cache_.setBlend({});
  cache_.setDepth({true, GL_LESS, true});
  auto base = program({ProgramKind::multi});
  if (!base) return base.error();
  auto draw = program({ProgramKind::merged_draw});
  if (!draw) return draw.error();
  auto baked = program({ProgramKind::merged_baked});
  if (!baked) return baked.error();
  // One loop in draw_order_, as every method draws its first pass: where
  // two surfaces' depths tie at a pixel (a shared edge, a crossing), the
  // first drawn owns it under GL_LESS, so it is drawn first under every
  // method (docs/accuracy.md, "Edges").
  enum class Base { baked, irradiance, ambient };
  const SurfaceProgram* programs[3] = {&**baked, &**draw, &**base};
  for (const Base kind : {Base::baked, Base::irradiance, Base::ambient}) {
    const SurfaceProgram& p = *programs[int(kind)];
    cache_.useProgram(p.program.id());
    setViewProj(p.view_proj);
    glUniform1i(p.texture, 0);
    if (kind != Base::ambient) {
      glUniform1i(p.light_texture, 1);
    } else {
      glUniform3fv(p.ambient, 1, glm::value_ptr(glm::vec3(scene_.ambient)));
    }
  }
  bindGeometry(vertices_.id());
  for (int s : draw_order_) {
    const bool merged = plan.surfaces[s].method == Method::merged;
    const Base kind = !merged ? Base::ambient : merged_[s].albedo ? Base::baked : Base::irradiance;
    if (kind != Base::ambient || folded_[s] < 0) {
      const SurfaceProgram& p = *programs[int(kind)];
      cache_.useProgram(p.program.id());
      if (kind != Base::ambient) {
        const MergedTexture& m = merged_[s];
        cache_.bindTexture(1, m.texture.id());
        glUniform1f(p.headroom, m.headroom());
        // (a, b) -> the texels inside the one-texel ring.
        const float w = float(m.width), h = float(m.height);
        glUniform4f(p.ab_map, (w - 2) / w, (h - 2) / h, 1 / w, 1 / h);
      }
      if (kind != Base::baked) bindMaterial(p, scene_.surfaces[s].material);
      drawSurface(s);
    }
    if (folded_[s] >= 0) {
      if (Status st = setupPass(s, plan, plan.passes[folded_[s]], true); !st) return st;
      drawSurface(s);
    }
  }
  return {};
}

Status RendererCore::drawPlannedLights(const Plan& plan) {
  // Light passes, added on top.
  cache_.setBlend({true, GL_ONE, GL_ONE});
  for (int s : draw_order_) {
    const SurfacePlan& sp = plan.surfaces[s];
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
      const PlannedPass& pass = plan.passes[i];
      if (pass.method == Method::merged || i == folded_[s]) continue;
      if (Status st = setupPass(s, plan, pass, false); !st) return st;
      cache_.setDepth({true, GL_EQUAL, false});
      drawClipRect(clip_first_[i], s);
    }
  }
  cache_.setScissor({});
  return {};
}

}  // namespace lucent::render
