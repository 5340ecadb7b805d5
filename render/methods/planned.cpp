// The planned methods (docs/architecture.md, "Methods" and "The pass
// planner"): multi, merged, auto, radial and volume are policies of one
// drawer. Each has its planner (lighting/planner.hpp); the drawer draws what
// the plan says per surface: a base pass (the merged texture, or albedo x
// ambient, maybe with a first pass of lights folded in), then light passes
// of up to K lights each, clipped to their footprints, added on top.
#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <optional>

#include <glm/gtc/type_ptr.hpp>

#include "platform/gl_alloc.hpp"
#include "platform/gl_label.hpp"
#include "lighting/planner.hpp"
#include "model/surface_geometry.hpp"
#include "render/methods/frame_context.hpp"
#include "render/methods/method_unit.hpp"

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

class Planned final : public MethodUnit {
 public:
  explicit Planned(FrameContext& ctx);
  Status draw(Method method) override;
  void report(MethodReport& r) const override {
    r.plan = last_plan_;
    r.merged_bytes = merged_bytes_;
    r.merged_half = merged_half_;
    r.buffer_bytes += batch_bytes_;
  }

 private:
  // The method's planner, made on first use from the device and descriptor.
  Planner& plannerFor(Method method);
  // Makes what the plan reads (maps, cookies, tables, volumes) and draws
  // its merges; false when an allocation failed and the frame must be
  // planned again without what failed.
  Result<bool> preparePlanned(Method method, const Plan& plan);
  // Every surface's base pass (its merge, or ambient and maybe a folded
  // pass of lights), then the light passes added on top.
  Status drawBase(const Plan& plan);
  Status drawLights(const Plan& plan);
  // A batch pass (docs/planner.md, "Batches"): its lights' footprint quads
  // summed in the light buffer, one draw a map, then albedo x that sum added
  // to the frame over the surface.
  Status drawBatch(int surface, int pass);
  // Every batch pass's quads, in one buffer for the frame (the fragment
  // count replays the frame's draws from their buffers after it).
  void prepareBatches(const Plan& plan);
  // setLightUniforms for p.light_count planned lights from plan.lights[first].
  void setPlannedLightUniforms(const SurfaceProgram& p, const Plan& plan, int first);
  Status mergeSurface(int surface, const Plan& plan, const PlannedPass& pass);
  std::uint64_t mergeSignature(int surface, const Plan& plan, const PlannedPass& pass) const;
  Status ensureMergeScratch(int width, int height);
  Status setupPass(int surface, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // A tiled surface's base passes, one a tile (see draw).
  Status drawTiledBase(int surface, const Plan& plan, const SurfaceProgram& ambient);
  // A white surface or tile (SurfacePlan::white): its base pass, with the
  // ambient program bound and its material set.
  void drawWhite(int surface, const SurfaceProgram& ambient);
  Status setupPixelPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // A map pass (program, maps, texgen, colours) for surface s, its lights
  // as preparePlanned placed them (planned_placed_).
  Status setupMapPass(int surface, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // radial and volume passes: any geometry, from light-relative coordinates.
  Status setupRadialPass(int surface, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // The pass's spots' cookies on units first_unit.., their projectors.
  void bindCookies(const SurfaceProgram& p, const Plan& plan, const PlannedPass& pass, int first_unit);
  // Makes every cookie, table and volume the plan reads; false when one
  // could not be (the plan is then made again without them).
  bool ensureShapes(const Plan& plan);

  std::map<Method, std::optional<Planner>> planners_;  // per planned method, made on its first frame
  const Plan* last_plan_ = nullptr;
  struct MergedTexture {
    Texture texture;
    Framebuffer fbo;  // RGBA16F only: rendered in place (see mergeSurface)
    int width = 0, height = 0;
    std::uint64_t signature = 0;
    bool valid = false;
    bool albedo = false;  // holds albedo x E (RGBA8), else E
    bool half = false;    // RGBA16F, else RGBA8 over kMergedHeadroom8
    std::size_t bytes = 0;
    float headroom_8 = RendererDesc::kMergedHeadroom8;  // from the plan's merged_peak
    float headroom() const { return half ? 1.f : headroom_8; }
  };
  std::vector<MergedTexture> merged_;
  // 8-bit merges render here and are copied into their surface's texture.
  struct MergeScratch {
    Texture texture;
    Framebuffer fbo;
    int width = 0, height = 0;
    std::size_t bytes = 0;
  } merge_scratch_;
  std::size_t merged_bytes_ = 0;
  bool merged_half_ = false;
  bool merge_alloc_failed_ = false;    // mergeSurface's last error was an allocation
  std::vector<char> merge_forbidden_;  // per surface: its merged texture could not be made
  std::vector<LightOnSurface> planned_placed_;  // per Plan::lights entry of a map or batch pass, this frame
  const LightBuffer* light_buffer_ = nullptr;   // where batches sum (made on the first batch)
  bool batches_forbidden_ = false;              // the light buffer could not be made
  Buffer batch_vertices_;  // this frame's batch quads (prepareBatches)
  std::size_t batch_bytes_ = 0;  // its store, as last uploaded
  std::vector<float> batch_data_;
  std::vector<std::pair<GLuint, int>> batch_order_;  // (map texture, light in the pass)
  struct BatchRun {
    GLuint map = 0;
    int first = 0, count = 0;  // vertices in batch_vertices_
  };
  std::vector<BatchRun> batch_runs_;
  std::vector<std::pair<int, int>> batch_range_;  // per planned pass: its runs [first, last)
  std::vector<PixelBox> batch_box_;               // per planned pass: its quads' window box
  std::vector<int> clip_first_;  // per planned pass: a clip box, or -1
  std::vector<char> folded_;     // per planned pass: drawn as its surface's (or tile's) base
  std::array<float, 16 * kMaxSpotsPerPass> projectors_{};
  std::array<float, 4 * kMaxRadialSlots> light_rel_{};
  std::array<int, FrameContext::kMaxLightsPerPass> planned_lights_{};  // a pass's lights and fade weights
  std::array<float, FrameContext::kMaxLightsPerPass> planned_weights_{};
  std::array<float, FrameContext::kMaxLightsPerPass> planned_windows_{};
  std::array<float, 8 * kMaxMultiLights> multi_texgen_{};
  std::array<float, 3 * kMaxMultiLights> multi_colors_{};
};

Planned::Planned(FrameContext& ctx) : MethodUnit(ctx) {
  const Caps& caps = ctx.display.caps();
  merged_.resize(ctx.scene.surfaces.size());
  // Merged textures in half-float where they can be rendered to and filtered.
  merged_half_ = ctx.desc.merged_f16 && caps.half_float_target && caps.hasExtension("GL_OES_texture_half_float_linear");
}

std::uint64_t Planned::mergeSignature(int s, const Plan& plan, const PlannedPass& pass) const {
  // Everything a merged texture depends on: a change in any re-merges it.
  std::uint64_t h = 1469598103934665603ull;
  const Surface& surface = ctx_.scene.surfaces[s];
  hashValue(h, ctx_.scene.ambient);
  hashValue(h, surface.quad);
  for (int k = 0; k < pass.count; ++k) {
    const PlannedLight& pl = plan.lights[pass.first + k];
    const Light& l = ctx_.scene.lights[pl.light];
    hashValue(h, pl.light);
    hashValue(h, pl.weight);
    hashValue(h, pl.window);
    hashValue(h, ctx_.now.position(size_t(pl.light)));
    hashValue(h, l.color);
    hashValue(h, l.attenuation);
    hashValue(h, l.type);
    hashValue(h, l.direction);
    hashValue(h, l.cutoff_deg);
    hashValue(h, l.exponent);
  }
  return h;
}

void Planned::setPlannedLightUniforms(const SurfaceProgram& p, const Plan& plan, int first) {
  for (int k = 0; k < p.light_count; ++k) {
    planned_lights_[k] = plan.lights[first + k].light;
    planned_weights_[k] = plan.lights[first + k].weight;
    planned_windows_[k] = plan.lights[first + k].window;
  }
  ctx_.setLightUniforms(p, planned_lights_.data(), planned_weights_.data(), planned_windows_.data());
}

Status Planned::ensureMergeScratch(int width, int height) {
  MergeScratch& t = merge_scratch_;
  if (t.texture && t.width >= width && t.height >= height) return {};
  const int w = std::max(width, t.width), h = std::max(height, t.height);
  merged_bytes_ -= t.bytes;
  t = {};
  t.texture = genTexture();
  ctx_.cache.bindNewTexture(0, t.texture.id());
  labelGlObject(GlObject::texture, t.texture.id(), "merge scratch");
  setTextureSampling(GL_NEAREST, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  t.fbo = genFramebuffer();
  ctx_.cache.bindNewFramebuffer(t.fbo.id());
  labelGlObject(GlObject::framebuffer, t.fbo.id(), "merge scratch");
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture.id(), 0);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  ctx_.cache.bindFramebuffer(ctx_.target.framebuffer());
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

Status Planned::mergeSurface(int s, const Plan& plan, const PlannedPass& pass) {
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
    ctx_.cache.bindNewTexture(0, m.texture.id());
    if (glLabelsOn()) labelGlObject(GlObject::texture, m.texture.id(), "merged surface " + std::to_string(s));
    setTextureSampling(GL_LINEAR, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, m.width, m.height, 0, GL_RGBA,
                 half ? GLenum(GL_HALF_FLOAT_OES) : GLenum(GL_UNSIGNED_BYTE), nullptr);
    if (half) {
      // Copying out of a float framebuffer is not GLES2 core: render in place.
      m.fbo = genFramebuffer();
      ctx_.cache.bindNewFramebuffer(m.fbo.id());
      if (glLabelsOn()) labelGlObject(GlObject::framebuffer, m.fbo.id(), "merged surface " + std::to_string(s));
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m.texture.id(), 0);
    }
    const bool complete = !half || glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    if (GLenum e = allocationError(GlAlloc::merged); e != GL_NO_ERROR || !complete) {
      ctx_.cache.bindFramebuffer(ctx_.target.framebuffer());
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
  const bool recording = ctx_.cache.recording();
  ctx_.cache.setRecording(false);  // a merge is not a frame pass (nor counted as one)
  ctx_.cache.bindFramebuffer(half ? m.fbo.id() : merge_scratch_.fbo.id());
  ctx_.cache.viewport(0, 0, m.width, m.height);
  ctx_.cache.setDepth({false, GL_LESS, false});
  ctx_.bindGeometry(ctx_.quads());
  for (int first = 0; first < pass.count; first += ctx_.lights_per_pass) {
    const int n = std::min(ctx_.lights_per_pass, pass.count - first);
    auto p = ctx_.program({m.albedo ? ProgramKind::merge_albedo : ProgramKind::merge_irradiance, n});
    if (!p) return p.error();
    ctx_.cache.setBlend(first == 0 ? BlendState{} : BlendState{true, GL_ONE, GL_ONE});
    ctx_.cache.useProgram((*p)->program.id());
    const glm::vec3 amb = first == 0 ? glm::vec3(ctx_.scene.ambient) : glm::vec3(0);
    glUniform3fv((*p)->ambient, 1, glm::value_ptr(amb));
    const Quad& quad = ctx_.scene.surfaces[s].quad;
    glUniform2f((*p)->border, 1.f / float(m.width - 2), 1.f / float(m.height - 2));
    glUniform3fv((*p)->edge_u, 1, glm::value_ptr(glm::vec3(quad.u)));
    glUniform3fv((*p)->edge_v, 1, glm::value_ptr(glm::vec3(quad.v)));
    glUniform2f((*p)->uv_scale, float(ctx_.scene.surfaces[s].uv_scale.x), float(ctx_.scene.surfaces[s].uv_scale.y));
    const float k = 1.f / m.headroom();
    if (m.albedo) {
      glUniform1i((*p)->texture, 0);
      glUniform1f((*p)->out_scale, k);
      ctx_.bindMaterial(**p, ctx_.scene.surfaces[s].material);
    } else {
      glUniform3f((*p)->floor, 0.f, 0.f, 0.f);
      glUniform3f((*p)->scale, k, k, k);
    }
    setPlannedLightUniforms(**p, plan, pass.first + first);
    ctx_.drawQuad(s);
  }
  if (!half) {
    ctx_.cache.bindTexture(0, m.texture.id());
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, m.width, m.height);
  }
  m.signature = sig;
  m.valid = true;
  ++ctx_.stats.merges;
  ctx_.cache.bindFramebuffer(ctx_.target.framebuffer());
  ctx_.cache.viewport(0, 0, ctx_.target.width(), ctx_.target.height());
  ctx_.bindGeometry(ctx_.triangles());
  ctx_.cache.setRecording(recording);
  return {};
}

void Planned::bindCookies(const SurfaceProgram& p, const Plan& plan, const PlannedPass& pass,
                               int first_unit) {
  if (pass.spots == 0) return;
  const int size = ctx_.lights.shapes().desc().cookie_size;
  for (int j = 0; j < pass.spots; ++j) {
    const int l = plan.lights[pass.first + j].light;
    const Light& light = ctx_.scene.lights[l];
    const glm::mat4 m(spotProjector(light, ctx_.now.position(size_t(l)) - ctx_.camera.origin, size));
    std::memcpy(&projectors_[16 * j], glm::value_ptr(m), 16 * sizeof(float));
    const LightShapeCache::Shape* cookie = ctx_.lights.shapes().cookie(light, ctx_.cache);  // made by ensureShapes
    ctx_.cache.bindTexture(first_unit + j, cookie ? cookie->texture.id() : ctx_.whiteTexture());
  }
  glUniformMatrix4fv(p.projector, pass.spots, GL_FALSE, projectors_.data());
}

bool Planned::ensureShapes(const Plan& plan) {
  for (const PlannedPass& pass : plan.passes) {
    if (pass.kind != PassKind::map && pass.kind != PassKind::radial && pass.kind != PassKind::volume) continue;
    for (int k = 0; k < pass.count; ++k) {
      const Light& light = ctx_.scene.lights[plan.lights[pass.first + k].light];
      if (k < pass.spots && !ctx_.lights.shapes().cookie(light, ctx_.cache)) return false;
      if (pass.kind == PassKind::map) continue;
      const double R = plan.light_extent[plan.lights[pass.first + k].light];
      if (!(pass.kind == PassKind::radial
                ? ctx_.lights.shapes().radial(light.attenuation, R, ctx_.cache)
                : ctx_.lights.shapes().volume(light.attenuation, volumeExtent(R, ctx_.lights.shapes().desc().volume_size), ctx_.cache)))
        return false;
    }
  }
  return true;
}

Status Planned::setupPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient) {
  switch (pass.kind) {
    case PassKind::map: return setupMapPass(s, plan, pass, with_ambient);
    case PassKind::radial:
    case PassKind::volume: return setupRadialPass(s, plan, pass, with_ambient);
    case PassKind::pixel: return setupPixelPass(s, plan, pass, with_ambient);
    case PassKind::merged: break;  // drawn from its texture (drawBase), never set up
    case PassKind::batch: break;   // drawn as quads (drawBatch), never set up
  }
  return platformError("surface " + std::to_string(s) + ": a " + passKindName(pass.kind) +
                       " pass has no light pass to set up");
}

Status Planned::setupRadialPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient) {
  const bool volume = pass.kind == PassKind::volume;
  auto p = ctx_.program({volume ? ProgramKind::volume : ProgramKind::radial, pass.count, pass.spots, ctx_.desc.lambert_per_vertex});
  if (!p) return p.error();
  const SurfaceProgram& prog = **p;
  ctx_.cache.useProgram(prog.program.id());
  ctx_.setViewProj(prog.view_proj);
  const glm::vec3 ambient = with_ambient ? glm::vec3(ctx_.scene.ambient) : glm::vec3(0);
  glUniform3fv(prog.ambient, 1, glm::value_ptr(ambient));
  glUniform1i(prog.texture, 0);
  for (int k = 0; k < pass.count; ++k) {
    const PlannedLight& pl = plan.lights[pass.first + k];
    const Light& light = ctx_.scene.lights[pl.light];
    const double R = volume ? volumeExtent(plan.light_extent[pl.light], ctx_.lights.shapes().desc().volume_size)
                            : plan.light_extent[pl.light];
    const LightShapeCache::Shape* shape =
        volume ? ctx_.lights.shapes().volume(light.attenuation, R, ctx_.cache) : ctx_.lights.shapes().radial(light.attenuation, R, ctx_.cache);
    const glm::dvec3& pos = ctx_.now.position(size_t(pl.light));
    const glm::vec4 rel(ctx_.camera.toGpu(pos), float(1.0 / (volume ? 2 * R : R)));
    std::memcpy(&light_rel_[4 * k], glm::value_ptr(rel), 4 * sizeof(float));
    const glm::vec3 color = shape ? glm::vec3(light.color * (double(pl.weight) * shape->scale)) : glm::vec3(0);
    std::memcpy(&multi_colors_[3 * k], glm::value_ptr(color), 3 * sizeof(float));
    const GLuint id = shape ? shape->texture.id() : 0;
    if (volume)
      ctx_.cache.bindTexture3D(1 + k, id);
    else
      ctx_.cache.bindTexture(1 + k, shape ? id : ctx_.whiteTexture());
  }
  glUniform4fv(prog.light_rel, pass.count, light_rel_.data());
  glUniform3fv(prog.colors, pass.count, multi_colors_.data());
  bindCookies(prog, plan, pass, 1 + pass.count);
  ctx_.bindMaterial(prog, ctx_.scene.surfaces[s].material);
  return {};
}

Status Planned::setupMapPass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient) {
  auto p = ctx_.program({ProgramKind::multi, pass.count, pass.spots});
  if (!p) return p.error();
  const SurfaceProgram& prog = **p;
  const Surface& surface = ctx_.scene.surfaces[s];
  ctx_.cache.useProgram(prog.program.id());
  bindCookies(prog, plan, pass, 1 + pass.count);
  ctx_.setViewProj(prog.view_proj);
  const glm::vec3 ambient = with_ambient ? glm::vec3(ctx_.scene.ambient) : glm::vec3(0);
  glUniform3fv(prog.ambient, 1, glm::value_ptr(ambient));
  glUniform1i(prog.texture, 0);
  ctx_.bindMaterial(prog, surface.material);
  for (int k = 0; k < pass.count; ++k) {
    const PlannedLight& pl = plan.lights[pass.first + k];
    const LightOnSurface& placed = planned_placed_[pass.first + k];  // placed by preparePlanned
    const LightMapCache::Entry* map = placed.lit ? ctx_.lights.mapFor(std::size_t(s), placed) : nullptr;
    const glm::vec3 color = map ? glm::vec3(placed.brightness * double(pl.weight)) : glm::vec3(0);
    const TexgenMatrix tg = map ? lightTexgen(ctx_.now.surfaceFrame(size_t(s)), placed, ctx_.lights.fittedExtent(s, pl.light, placed, *map)) : TexgenMatrix{};
    std::memcpy(&multi_texgen_[8 * k], glm::value_ptr(ctx_.camera.rowToGpu(tg.row_s)), 4 * sizeof(float));
    std::memcpy(&multi_texgen_[8 * k + 4], glm::value_ptr(ctx_.camera.rowToGpu(tg.row_t)), 4 * sizeof(float));
    std::memcpy(&multi_colors_[3 * k], glm::value_ptr(color), 3 * sizeof(float));
    ctx_.cache.bindTexture(1 + k, map ? map->texture.id() : ctx_.whiteTexture());
  }
  glUniform4fv(prog.texgen, 2 * pass.count, multi_texgen_.data());
  glUniform3fv(prog.colors, pass.count, multi_colors_.data());
  return {};
}

Status Planned::setupPixelPass(int s, const Plan& plan, const PlannedPass& pass,
                                    bool with_ambient) {
  // A near light's near field needs the windowed variant (docs/planner.md, "Near lights").
  const auto windowed = std::any_of(plan.lights.begin() + pass.first, plan.lights.begin() + pass.first + pass.count,
                                    [](const PlannedLight& l) { return l.window != 0.f; });
  auto p = ctx_.program({windowed ? ProgramKind::pixel_window : ProgramKind::reference, pass.count});
  if (!p) return p.error();
  ctx_.cache.useProgram((*p)->program.id());
  ctx_.setViewProj((*p)->view_proj);
  const glm::vec3 ambient = with_ambient ? glm::vec3(ctx_.scene.ambient) : glm::vec3(0);
  glUniform3fv((*p)->ambient, 1, glm::value_ptr(ambient));
  glUniform1i((*p)->texture, 0);
  ctx_.bindMaterial(**p, ctx_.scene.surfaces[s].material);
  setPlannedLightUniforms(**p, plan, pass.first);
  return {};
}

Planner& Planned::plannerFor(Method method) {
  std::optional<Planner>& planner = planners_[method];
  if (!planner) {
    PlanDesc d;
    d.method = method;
    d.budget = ctx_.desc.budget;
    d.lights_per_pass = ctx_.desc.lights_per_pass;
    d.reference_lights_per_pass = ctx_.lights_per_pass;
    d.width = ctx_.target.width();
    d.height = ctx_.target.height();
    d.merge_budget_bytes = ctx_.desc.merge_budget_bytes;
    d.merged_texel_bytes = merged_half_ ? 8 : 4;
    d.clip = ctx_.desc.clip;
    d.merged_texels_per_height = ctx_.desc.merged_texels_per_height;
    d.error_target = ctx_.desc.error_target;
    d.costs = ctx_.desc.costs;
    d.lattice_steps = ctx_.lights.maps().desc().lattice_steps;
    d.l8_maps = ctx_.lights.maps().format() == MapFormat::l8;
    d.map_size = ctx_.lights.maps().size();
    d.map_fine_size = ctx_.lights.maps().fineSize() > 0 ? ctx_.lights.maps().fineSize() : -1;
    d.map_max_u = ctx_.lights.maps().desc().max_u;
    d.map_admits = [this](const Mix& mix, double u, const glm::dvec3& b, double dim) {
      return ctx_.lights.maps().admit(mix, u, b, dim);
    };
    d.maps = !ctx_.lights.mapsFailed();
    d.shapes = !ctx_.lights.shapesFailed();
    d.volumes = ctx_.lights.shapes().volumesAvailable() && (ctx_.desc.volumes || method == Method::volume);
    d.table_size = ctx_.lights.shapes().desc().table_size;
    d.cookie_size = ctx_.lights.shapes().desc().cookie_size;
    d.volume_size = ctx_.lights.shapes().desc().volume_size;
    d.batches = ctx_.desc.batches && !batches_forbidden_ && ctx_.mayUseLightBuffer();
    d.per_pixel_highp = ctx_.highp;
    d.white = ctx_.desc.white;
    d.split = ctx_.desc.split;
    planner.emplace(ctx_.scene, d);
    for (size_t s = 0; s < merge_forbidden_.size(); ++s)
      if (merge_forbidden_[s]) planner->forbidMerge(int(s));
  }
  return *planner;
}

Result<bool> Planned::preparePlanned(Method method, const Plan& plan) {
  const auto readsMaps = [](const PlannedPass& p) { return p.kind == PassKind::map || p.kind == PassKind::batch; };
  if (std::any_of(plan.passes.begin(), plan.passes.end(), [](const PlannedPass& p) { return p.kind == PassKind::batch; })) {
    light_buffer_ = ctx_.lightBuffer(LightBufferUse::sum, "auto", "no batches: dense surfaces drawn in tiles");
    if (!light_buffer_) {
      // Out of GPU memory for it: plan again without batches, for good.
      batches_forbidden_ = true;
      for (auto& [m, p] : planners_)
        if (p) p->forbidBatches();
      return false;
    }
  }
  // Light maps only once a map pass needs them (merged-only frames don't).
  if (std::any_of(plan.passes.begin(), plan.passes.end(), readsMaps)) {
    ctx_.lights.ensureMaps();
    // Each map pass light placed once, and every map the passes read made
    // before any is bound: a build that runs out of memory remakes them all
    // (smaller), or fails.
    planned_placed_.resize(plan.lights.size());
    for (size_t s = 0; s < plan.surfaces.size(); ++s) {
      const SurfacePlan& sp = plan.surfaces[s];
      for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
        const PlannedPass& pass = plan.passes[i];
        if (!readsMaps(pass)) continue;
        for (int k = pass.first; k < pass.first + pass.count; ++k) {
          const int l = plan.lights[k].light;
          LightOnSurface& placed = planned_placed_[k];
          placed = placeLight(ctx_.scene.surfaces[s], ctx_.now.surfaceFrame(s), ctx_.scene.lights[l], ctx_.now.position(size_t(l)),
                              ctx_.now.cutoff());
          if (placed.lit) (void)ctx_.lights.mapFor(s, placed);
        }
      }
    }
    if (ctx_.lights.mapsFailed() && planners_[method]->desc().maps) {
      // No maps after all (out of GPU memory): plan again without them.
      planners_[method].reset();
      return false;
    }
  }
  if (!ctx_.lights.shapesFailed() && !ensureShapes(plan)) {
    // Out of GPU memory for a cookie, table or volume: those lights per pixel.
    ctx_.lights.markShapesFailed();
    ctx_.warnings.push_back("GL_OUT_OF_MEMORY creating a spot cookie or falloff table; spots and curved pieces are drawn per pixel");
    for (auto& [m, p] : planners_) p.reset();
    return false;
  }
  const size_t nS = ctx_.scene.surfaces.size();
  // Merges first (they switch framebuffers).
  for (size_t s = 0; s < nS; ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    if (sp.kind != PassKind::merged) continue;
    merge_alloc_failed_ = false;
    if (Status st = mergeSurface(int(s), plan, plan.passes[sp.first_pass]); !st) {
      if (!merge_alloc_failed_) return st.error();
      // Out of GPU memory for its texture: this surface is not merged again
      // (multi or per pixel instead), and the frame is planned anew.
      ctx_.warnings.push_back("surface " + std::to_string(s) + ": " + st.error().message + "; drawn unmerged");
      merge_forbidden_.resize(nS, 0);
      merge_forbidden_[s] = 1;  // for every planner, now and made later
      for (auto& [m, p] : planners_)
        if (p) p->forbidMerge(int(s));
      return false;
    }
  }
  return true;
}

Status Planned::draw(Method method) {
  // A GL allocation that fails (the maps, a shape, a merged texture) takes
  // away what failed, and the frame is planned again. Each can fail once
  // (the maps and shapes as a whole, a merge per surface), so this ends.
  const Plan* planned = nullptr;
  for (;;) {
    planned = &plannerFor(method).update(ctx_.now);
    last_plan_ = planned;
    Result<bool> ready = preparePlanned(method, *planned);
    if (!ready) return ready.error();
    if (*ready) break;
  }
  const Plan& plan = *planned;
  const size_t nS = ctx_.scene.surfaces.size();
  if (ctx_.stats.merges == 0 && merge_scratch_.texture) {
    // Static merges are done: give the shared target back until one re-merges.
    merged_bytes_ -= merge_scratch_.bytes;
    merge_scratch_ = {};
  }
  ctx_.clearClipRects();
  clip_first_.assign(plan.passes.size(), -1);
  for (size_t s = 0; s < nS; ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
      const PlannedPass& pass = plan.passes[i];
      if (pass.kind != PassKind::merged && pass.kind != PassKind::batch && (pass.clipped() || pass.tile >= 0))
        clip_first_[i] = ctx_.appendClipRect(int(s), pass.lo, pass.hi, pass.tile >= 0 ? &plan.tiles[pass.tile].box : nullptr);
    }
  }
  // A surface's first light pass becomes its base pass (ambient + its lights
  // in one pass) when it covers at least half the surface anyway; a tiled
  // surface's base is drawn tile by tile, each tile's first pass folded in
  // where it covers half the tile's box.
  folded_.assign(plan.passes.size(), 0);
  for (size_t s = 0; s < nS; ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    if (sp.kind == PassKind::merged || sp.pass_count == 0) continue;
    if (sp.tile_count > 0) {
      for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) {
        const PlannedTile& tile = plan.tiles[t];
        if (tile.pass_count == 0) continue;
        const int c = clip_first_[tile.first_pass];
        const double covered = c < 0 ? tile.box.area() : double(ctx_.clipRect(c).width) * ctx_.clipRect(c).height;
        if (covered >= kFoldArea * tile.box.area()) folded_[tile.first_pass] = 1;
      }
      continue;
    }
    const PlannedPass& first = plan.passes[sp.first_pass];
    const glm::dvec2 extent = first.hi - first.lo;
    if (first.kind != PassKind::merged && first.kind != PassKind::batch && extent.x * extent.y >= kFoldArea)
      folded_[sp.first_pass] = 1;
  }

  prepareBatches(plan);
  if (Status st = drawBase(plan); !st) return st;
  return drawLights(plan);
}

Status Planned::drawBase(const Plan& plan) {
  // Base passes: albedo x merged irradiance, else albedo x ambient (and
  // maybe lights).
  ctx_.cache.setBlend({});
  ctx_.cache.setDepth({true, GL_LESS, true});
  auto base = ctx_.program({ProgramKind::multi});
  if (!base) return base.error();
  auto draw = ctx_.program({ProgramKind::merged_draw});
  if (!draw) return draw.error();
  auto baked = ctx_.program({ProgramKind::merged_baked});
  if (!baked) return baked.error();
  // One loop in ctx_.drawOrder(), as every method draws its first pass: where
  // two surfaces' depths tie at a pixel (a shared edge, a crossing), the
  // first drawn owns it under GL_LESS, so it is drawn first under every
  // method (docs/accuracy.md, "Edges").
  enum class Base { baked, irradiance, ambient };
  const SurfaceProgram* programs[3] = {&**baked, &**draw, &**base};
  for (const Base kind : {Base::baked, Base::irradiance, Base::ambient}) {
    const SurfaceProgram& p = *programs[int(kind)];
    ctx_.cache.useProgram(p.program.id());
    ctx_.setViewProj(p.view_proj);
    glUniform1i(p.texture, 0);
    if (kind != Base::ambient) {
      glUniform1i(p.light_texture, 1);
    } else {
      glUniform3fv(p.ambient, 1, glm::value_ptr(glm::vec3(ctx_.scene.ambient)));
    }
  }
  ctx_.bindGeometry(ctx_.triangles());
  for (int s : ctx_.drawOrder()) {
    const SurfacePlan& sp = plan.surfaces[s];
    const bool merged = sp.kind == PassKind::merged;
    if (!merged && sp.tile_count > 0) {
      if (Status st = drawTiledBase(s, plan, *programs[int(Base::ambient)]); !st) return st;
      continue;
    }
    const bool folded = !merged && sp.pass_count > 0 && folded_[sp.first_pass];
    const Base kind = !merged ? Base::ambient : merged_[s].albedo ? Base::baked : Base::irradiance;
    if (kind != Base::ambient || !folded) {
      const SurfaceProgram& p = *programs[int(kind)];
      ctx_.cache.useProgram(p.program.id());
      if (kind != Base::ambient) {
        const MergedTexture& m = merged_[s];
        ctx_.cache.bindTexture(1, m.texture.id());
        glUniform1f(p.headroom, m.headroom());
        // (a, b) -> the texels inside the one-texel ring.
        const float w = float(m.width), h = float(m.height);
        glUniform4f(p.ab_map, (w - 2) / w, (h - 2) / h, 1 / w, 1 / h);
      }
      if (kind != Base::baked) ctx_.bindMaterial(p, ctx_.scene.surfaces[s].material);
      if (sp.white) {
        drawWhite(s, p);
      } else {
        ctx_.drawSurface(s);
      }
    }
    if (folded) {
      if (Status st = setupPass(s, plan, plan.passes[sp.first_pass], true); !st) return st;
      ctx_.drawSurface(s);
    }
  }
  return {};
}

void Planned::drawWhite(int s, const SurfaceProgram& ambient) {
  // albedo x kWhiteAmbient: 1 in each channel the albedo has (the planner
  // found the ambient and the lights past 1 there), 0 where it has none.
  glUniform3f(ambient.ambient, float(kWhiteAmbient), float(kWhiteAmbient), float(kWhiteAmbient));
  ctx_.drawSurface(s);
  glUniform3fv(ambient.ambient, 1, glm::value_ptr(glm::vec3(ctx_.scene.ambient)));
}

Status Planned::drawTiledBase(int s, const Plan& plan, const SurfaceProgram& ambient) {
  // Tile by tile, each inside its box (the boxes meet without overlapping):
  // its first pass with ambient where folded, else ambient alone.
  const SurfacePlan& sp = plan.surfaces[s];
  for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) {
    const PlannedTile& tile = plan.tiles[t];
    ctx_.cache.setScissor({true, tile.box.x0, tile.box.y0, tile.box.x1 - tile.box.x0, tile.box.y1 - tile.box.y0});
    if (tile.pass_count > 0 && folded_[tile.first_pass]) {
      if (Status st = setupPass(s, plan, plan.passes[tile.first_pass], true); !st) return st;
    } else {
      ctx_.cache.useProgram(ambient.program.id());
      ctx_.bindMaterial(ambient, ctx_.scene.surfaces[s].material);
      if (tile.white) {
        drawWhite(s, ambient);
        continue;
      }
    }
    ctx_.drawSurface(s);
  }
  ctx_.cache.setScissor({});  // the surfaces after it are drawn whole
  return {};
}

Status Planned::drawLights(const Plan& plan) {
  // Light passes, added on top.
  ctx_.cache.setBlend({true, GL_ONE, GL_ONE});
  for (int s : ctx_.drawOrder()) {
    const SurfacePlan& sp = plan.surfaces[s];
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
      const PlannedPass& pass = plan.passes[i];
      if (pass.kind == PassKind::merged || folded_[i]) continue;
      if (pass.kind == PassKind::batch) {
        if (Status st = drawBatch(s, i); !st) return st;
        ctx_.cache.setBlend({true, GL_ONE, GL_ONE});
        continue;
      }
      if (Status st = setupPass(s, plan, pass, false); !st) return st;
      ctx_.cache.setDepth({true, GL_EQUAL, false});
      ctx_.drawClipRect(clip_first_[i], s);
    }
    // A merged surface's white tiles: its merge is drawn whole as its base,
    // so albedo x kWhiteAmbient is added over each (clamped to 1 there).
    // The ambient program is set up once a surface, then each tile's box.
    if (sp.kind != PassKind::merged) continue;
    const SurfaceProgram* ambient = nullptr;
    for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) {
      const PlannedTile& tile = plan.tiles[t];
      if (!tile.white) continue;
      if (!ambient) {
        auto p = ctx_.program({ProgramKind::multi});
        if (!p) return p.error();
        ambient = &**p;
        ctx_.cache.useProgram(ambient->program.id());
        ctx_.setViewProj(ambient->view_proj);
        ctx_.bindMaterial(*ambient, ctx_.scene.surfaces[s].material);
        ctx_.cache.setDepth({true, GL_EQUAL, false});
      }
      ctx_.cache.setScissor({true, tile.box.x0, tile.box.y0, tile.box.x1 - tile.box.x0, tile.box.y1 - tile.box.y0});
      drawWhite(s, *ambient);
    }
  }
  ctx_.cache.setScissor({});
  return {};
}

void Planned::prepareBatches(const Plan& plan) {
  batch_data_.clear();
  batch_runs_.clear();
  batch_range_.assign(plan.passes.size(), {0, 0});
  batch_box_.assign(plan.passes.size(), PixelBox{});
  for (size_t s = 0; s < plan.surfaces.size(); ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    const Surface& surface = ctx_.scene.surfaces[s];
    const SurfaceFrame& frame = ctx_.now.surfaceFrame(s);
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
      const PlannedPass& pass = plan.passes[i];
      if (pass.kind != PassKind::batch) continue;
      // Each light's quad: its footprint on the quad as the planner found
      // it (where a pass of it would be clipped), its corners' map
      // coordinates from its texgen (affine in the plane, so exact at every
      // fragment) and c / D0 x its weight. In map order, so that a map is
      // bound once.
      batch_order_.clear();
      for (int k = pass.first; k < pass.first + pass.count; ++k) {
        const LightOnSurface& placed = planned_placed_[k];  // placed by preparePlanned
        const LightMapCache::Entry* map = placed.lit ? ctx_.lights.mapFor(s, placed) : nullptr;
        if (map) batch_order_.push_back({map->texture.id(), k});
      }
      std::stable_sort(batch_order_.begin(), batch_order_.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      const int first_run = int(batch_runs_.size());
      glm::dvec2 lit_lo(1), lit_hi(0);  // the quads' union in (a, b)
      for (const auto& [texture, k] : batch_order_) {
        const PlannedLight& pl = plan.lights[k];
        const LightOnSurface& placed = planned_placed_[k];
        const glm::dvec2 lo = pl.lo, hi = pl.hi;
        if (!(hi.x > lo.x && hi.y > lo.y)) continue;  // off the quad
        lit_lo = glm::min(lit_lo, lo), lit_hi = glm::max(lit_hi, hi);
        const TexgenMatrix tg =
            lightTexgen(frame, placed, ctx_.lights.fittedExtent(int(s), pl.light, placed, *ctx_.lights.mapFor(s, placed)));
        const glm::vec3 color(placed.brightness * double(pl.weight));
        const glm::dvec2 corner[6] = {lo, {hi.x, lo.y}, hi, lo, hi, {lo.x, hi.y}};
        for (const glm::dvec2& ab : corner) {
          const glm::dvec4 p(surface.quad.origin + ab.x * surface.quad.u + ab.y * surface.quad.v, 1.0);
          appendVertex(batch_data_, ctx_.camera.toGpu(glm::dvec3(p)), color,
                       glm::vec2(float(glm::dot(tg.row_s, p)), float(glm::dot(tg.row_t, p))), glm::vec2(ab));
        }
        const int vertex = int(batch_data_.size() / kFloatsPerVertex) - 6;
        if (int(batch_runs_.size()) == first_run || batch_runs_.back().map != texture)
          batch_runs_.push_back({texture, vertex, 0});
        batch_runs_.back().count += 6;
      }
      batch_range_[size_t(i)] = {first_run, int(batch_runs_.size())};
      PixelBox& box = batch_box_[size_t(i)];
      box = {0, 0, ctx_.target.width(), ctx_.target.height()};
      (void)pixelBoxOf(ctx_.camera, ctx_.target.width(), ctx_.target.height(), surface.quad, lit_lo, lit_hi, box);
    }
  }
  if (batch_runs_.empty()) return;
  const bool first_batch = !batch_vertices_;
  if (first_batch) batch_vertices_ = genBuffer();
  ctx_.cache.bindArrayBuffer(batch_vertices_.id());
  if (first_batch) labelGlObject(GlObject::buffer, batch_vertices_.id(), "batch quads");
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(batch_data_.size() * sizeof(float)), batch_data_.data(), GL_STREAM_DRAW);
  batch_bytes_ = batch_data_.size() * sizeof(float);
}

Status Planned::drawBatch(int s, int i) {
  const auto [first_run, last_run] = batch_range_[size_t(i)];
  if (first_run == last_run) return {};  // no quad lands on the surface
  const Surface& surface = ctx_.scene.surfaces[s];
  StateCache& cache = ctx_.cache;
  // Summed in the light buffer over the quads' window box, cleared first:
  // the box holds this surface's lights alone when its pass reads it
  // (another surface's quads may lie under its pixels). No depth test: the
  // adding pass below draws only where the surface is seen, in that box.
  const PixelBox& box = batch_box_[size_t(i)];
  const ScissorState scissor{true, box.x0, box.y0, std::max(box.x1 - box.x0, 0), std::max(box.y1 - box.y0, 0)};
  cache.setLightTarget(light_buffer_->fbo.id());
  cache.bindFramebuffer(light_buffer_->fbo.id());
  cache.setScissor(scissor);
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClear(GL_COLOR_BUFFER_BIT);
  auto bp = ctx_.program({ProgramKind::batch});
  if (!bp) return bp.error();
  const SurfaceProgram& batch = **bp;
  cache.useProgram(batch.program.id());
  ctx_.setViewProj(batch.view_proj);
  glUniform1i(batch.map, 0);
  cache.setBlend({true, GL_ONE, GL_ONE});
  cache.setDepth({false, GL_ALWAYS, false});
  ctx_.bindGeometry(batch_vertices_.id());
  for (int r = first_run; r < last_run; ++r) {
    cache.bindTexture(0, batch_runs_[size_t(r)].map);
    cache.drawArrays(GL_TRIANGLES, batch_runs_[size_t(r)].first, batch_runs_[size_t(r)].count, 6);  // a quad a light
  }
  // albedo x the sum, added to the frame where the surface is seen.
  cache.bindFramebuffer(ctx_.target.framebuffer());
  auto rp = useResolve(ctx_, *light_buffer_, true);
  if (!rp) return rp.error();
  ctx_.bindMaterial(**rp, surface.material);
  ctx_.drawSurface(s);  // rebinds the surfaces' triangles
  cache.setScissor({});
  return {};
}

}  // namespace

Result<std::unique_ptr<MethodUnit>> makePlanned(FrameContext& ctx) {
  return std::unique_ptr<MethodUnit>(std::make_unique<Planned>(ctx));
}

}  // namespace lucent::render
