#include "render/methods/frame_context.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/gtc/type_ptr.hpp>

#include "platform/gl_alloc.hpp"
#include "platform/gl_label.hpp"
#include "model/surface_geometry.hpp"
#include "gl/shader.hpp"

namespace lucent::render {

namespace {

constexpr int kStride = kFloatsPerVertex * sizeof(float);
// Uniform vectors the reference fragment shader needs besides its lights.
constexpr int kReferenceFixedUniforms = 4;
constexpr int kReferenceUniformsPerLight = 4;

// The context whose state cache matches the GL state of this thread's
// context. Another renderer (or context) in between makes it stale.
thread_local const FrameContext* tCacheOwner = nullptr;

GLint glWrap(Wrap w) { return w == Wrap::clamp ? GL_CLAMP_TO_EDGE : w == Wrap::mirror ? GL_MIRRORED_REPEAT : GL_REPEAT; }

}  // namespace

FrameContext::FrameContext(Display& d, const Scene& s, RenderTarget t, const RendererDesc& rd)
    : display(d), scene(s), desc(rd), now(s), target(std::move(t)), lights(s, cache, warnings) {}

FrameContext::~FrameContext() {
  if (tCacheOwner == this) tCacheOwner = nullptr;
}

void FrameContext::syncState() {
  if (tCacheOwner == this) return;
  cache.reset();
  cache.setFrameTarget(target.framebuffer());
  tCacheOwner = this;
}

Status FrameContext::init() {
  const Caps& caps = display.caps();
  highp = caps.fragment_highp;
  tCacheOwner = nullptr;
  syncState();
  camera = cameraMatrices(scene.camera, target.width(), target.height());
  if (target.fboFailed())
    warnings.push_back("frame target: the " + std::to_string(target.width()) + "x" + std::to_string(target.height()) +
                       " FBO could not be made (out of memory or incomplete); rendering into a pbuffer");
  initGeometry();
  if (Status st = initTextures(); !st) return st;
  if (Status st = initPrograms(); !st) return st;
  return lights.init(caps, display.ext(), desc.maps, desc.shapes, now);
}

Result<SurfaceProgram> FrameContext::makeProgram(const ProgramKey& key) {
  const ProgramRow& row = programRow(key.kind);
  const LightShapeCache* shapes = lights.shapeCache();
  const double cookie_edge = key.spots > 0 && shapes ? cookieEdge(shapes->desc().cookie_size) : 0;
  const Limits& limits = display.caps().limits;
  auto prog = buildProgram({row.vertex, row.fragment, programDefines(key, highp, cookie_edge),
                            limits.max_vertex_uniform_vectors, limits.max_fragment_uniform_vectors});
  if (!prog) return prog.error();
  SurfaceProgram p;
  p.program = std::move(prog.value());
  const GLuint id = p.program.id();
  cache.setProgramFetches(id, fetchesPerFragment(key, highp));
  if (glGroupsOn())
    cache.setProgramName(id, std::string(row.vertex) + " + " + row.fragment + ", " + std::to_string(key.lights) + " lights" +
                                 (key.spots ? ", " + std::to_string(key.spots) + " spots" : ""));
  for (const UniformSlot& u : uniformSlots())
    if (u.group & row.uniforms) p.*u.location = glGetUniformLocation(id, u.name);
  p.light_count = key.lights;
  if (row.light_samplers) {
    // Map (or table, volume) k on texture unit 1 + k, the cookies after
    // them, for good (unit 0 is the albedo).
    cache.useProgram(id);
    for (int k = 0; k < key.lights; ++k) {
      const std::string name = "u_map" + std::to_string(k);
      glUniform1i(glGetUniformLocation(id, name.c_str()), 1 + k);
    }
    for (int k = 0; k < key.spots; ++k) {
      const std::string name = "u_cookie" + std::to_string(k);
      glUniform1i(glGetUniformLocation(id, name.c_str()), 1 + key.lights + k);
    }
  }
  return p;
}

Result<const SurfaceProgram*> FrameContext::program(const ProgramKey& key) {
  if (auto it = programs_.find(key); it != programs_.end()) return &it->second;
  Result<SurfaceProgram> p = makeProgram(key);
  if (!p) return p.error();
  return &programs_.emplace(key, std::move(p.value())).first->second;
}

void FrameContext::initGeometry() {
  // Each surface's triangles (a quad's two, a mesh piece's own) in one
  // buffer, and every surface's quad again for merges.
  std::vector<float> v, quads;
  triangles_.first.clear();
  triangles_.count.clear();
  for (const Surface& s : scene.surfaces) {
    triangles_.first.push_back(int(v.size() / kFloatsPerVertex));
    appendSurfaceVertices(v, s, camera.origin);
    triangles_.count.push_back(int(v.size() / kFloatsPerVertex) - triangles_.first.back());
    appendQuadVertices(quads, s, camera.origin, {0, 0}, {1, 1});
  }
  triangles_.buffer = uploadVertices(cache, v, "surfaces' triangles");
  quads_ = uploadVertices(cache, quads, "surfaces' quads");
  geometry_bytes_ = (v.size() + quads.size()) * sizeof(float);
  draw_order_.resize(scene.surfaces.size());
  std::iota(draw_order_.begin(), draw_order_.end(), 0);
  std::stable_sort(draw_order_.begin(), draw_order_.end(), [&](int a, int b) {
    return scene.surfaces[a].material < scene.surfaces[b].material;
  });
}

// Out of GPU memory for a texture: the same at half the size (a power of
// two stays one), down to 1x1, with a warning. `uploaded`: the size made.
Result<Texture> FrameContext::uploadTexture(const Image& first, Wrap ws, Wrap wt, const std::string& what,
                                            glm::vec2& uploaded) {
  Image smaller;
  const Image* img = &first;
  for (;;) {
    Texture t = genTexture();
    cache.bindNewTexture(0, t.id());
    if (glLabelsOn()) labelGlObject(GlObject::texture, t.id(), what);
    setTextureSampling(GL_LINEAR, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(ws));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(wt));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, img->width, img->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 img->rgba.data());
    const GLenum e = allocationError(GlAlloc::texture);
    if (e == GL_NO_ERROR) {
      texture_bytes_ += img->rgba.size();
      uploaded = glm::vec2(img->width, img->height);
      return t;
    }
    if (e != GL_OUT_OF_MEMORY || (img->width == 1 && img->height == 1))
      return platformError(what + ": " + glErrorString(e) + " uploading a " + std::to_string(img->width) + "x" +
                           std::to_string(img->height) + " texture");
    Image half = resizeBilinear(*img, std::max(img->width / 2, 1), std::max(img->height / 2, 1));
    warnings.push_back(what + ": GL_OUT_OF_MEMORY for its " + std::to_string(img->width) + "x" +
                       std::to_string(img->height) + " texture; uploaded at " + std::to_string(half.width) + "x" +
                       std::to_string(half.height));
    smaller = std::move(half);
    img = &smaller;
  }
}

Status FrameContext::initTextures() {
  const Caps& caps = display.caps();
  // A 1x1 white for untextured materials keeps one shader variant.
  glm::vec2 last_upload(1, 1);
  material_textures_.resize(scene.materials.size());
  material_texture_sizes_.assign(scene.materials.size(), glm::vec2(1, 1));
  const auto pow2 = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    if (!m.texture) continue;
    const Image* img = m.texture.get();
    Image resized;
    // GLES2 core samples non-power-of-two textures only with CLAMP_TO_EDGE
    // on both axes (OES_texture_npot is not assumed); the loaders resample
    // the others, and this keeps it so for scenes built by hand.
    const bool npot_ok = m.wrap_s == Wrap::clamp && m.wrap_t == Wrap::clamp;
    const int maxSize = desc.max_texture_size > 0 ? std::min(desc.max_texture_size, caps.limits.max_texture_size)
                                                  : caps.limits.max_texture_size;
    if (img->width > maxSize || img->height > maxSize) {
      resized = resizeBilinear(*img, std::min(img->width, maxSize), std::min(img->height, maxSize));
      warnings.push_back((m.texture_path.empty() ? "material " + m.name : m.texture_path) + ": " +
                         std::to_string(img->width) + "x" + std::to_string(img->height) +
                         " is larger than this device's MAX_TEXTURE_SIZE " + std::to_string(maxSize) +
                         "; downscaled to " + std::to_string(resized.width) + "x" + std::to_string(resized.height));
      img = &resized;
    }
    if (!npot_ok && !(pow2(img->width) && pow2(img->height))) {
      resized = toPowerOfTwo(*img, maxSize);
      img = &resized;
    }
    auto t = uploadTexture(*img, m.wrap_s, m.wrap_t, m.texture_path.empty() ? "material " + m.name : m.texture_path,
                           last_upload);
    if (!t) return t.error();
    material_textures_[i] = std::move(t.value());
    material_texture_sizes_[i] = last_upload;
  }
  // After the materials, so LUCENT_INJECT_OOM=texture:1 hits the first of them.
  Image white(1, 1);
  std::fill(white.rgba.begin(), white.rgba.end(), 255);
  auto white_texture = uploadTexture(white, Wrap::repeat, Wrap::repeat, "the 1x1 white texture", last_upload);
  if (!white_texture) return white_texture.error();
  white_ = std::move(white_texture.value());
  return {};
}

Status FrameContext::initPrograms() {
  const Caps& caps = display.caps();
  auto unlit = makeProgram({ProgramKind::unlit});
  if (!unlit) return unlit.error();
  unlit_ = std::move(unlit.value());
  auto count = makeProgram({ProgramKind::count});
  if (!count) return count.error();
  count_ = std::move(count.value());
  // The reference uses what the device offers, in passes if needed.
  const int available =
      (caps.limits.max_fragment_uniform_vectors - kReferenceFixedUniforms) / kReferenceUniformsPerLight;
  lights_per_pass = std::clamp(available, 1, kMaxLightsPerPass);
  all_lights_.resize(scene.lights.size());
  std::iota(all_lights_.begin(), all_lights_.end(), 0);
  light_position_.assign(static_cast<size_t>(kMaxLightsPerPass) * 4, 0.f);
  light_color_ = light_atten_ = light_dir_ = light_position_;
  return {};
}

void FrameContext::bindGeometry(GLuint buffer) {
  cache.bindArrayBuffer(buffer);
  geometry_ = buffer;
  glEnableVertexAttribArray(kAttribPosition);
  glEnableVertexAttribArray(kAttribNormal);
  glEnableVertexAttribArray(kAttribUv);
  glEnableVertexAttribArray(kAttribAb);
  glVertexAttribPointer(kAttribPosition, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glVertexAttribPointer(kAttribNormal, 3, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<const void*>(3 * sizeof(float)));
  glVertexAttribPointer(kAttribUv, 2, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<const void*>(6 * sizeof(float)));
  glVertexAttribPointer(kAttribAb, 2, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<const void*>(8 * sizeof(float)));
}

void FrameContext::beginFrame() {
  syncState();
  stats = {};
  cache.resetCounters();
  cache.clearRecording();
  cache.setRecording(true);
  cache.bindFramebuffer(target.framebuffer());
  cache.viewport(0, 0, target.width(), target.height());
  cache.setDepth({true, GL_LESS, true});  // depth writes must be on to clear
  cache.setScissor({});  // and the scissor off (a frame cut short by an error may leave it on)
  glClearColor(0.f, 0.f, 0.f, 1.f);
  glClearDepthf(1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  bindGeometry(triangles_.buffer.id());
}

void FrameContext::bindMaterial(const SurfaceProgram& p, int material) {
  const Material& m = scene.materials[material];
  cache.bindTexture(0, material_textures_[material] ? material_textures_[material].id() : white_.id());
  if (p.texture_size >= 0)
    glUniform2f(p.texture_size, material_texture_sizes_[material].x, material_texture_sizes_[material].y);
  if (p.base_color >= 0) glUniform3f(p.base_color, float(m.base_color.r), float(m.base_color.g), float(m.base_color.b));
}

void FrameContext::drawSurface(int surface) {
  // A clip buffer or the quads left bound are not the surface's triangles.
  const SurfaceBuffer& b = *surfaces_in_use_;
  if (geometry_ != b.buffer.id()) bindGeometry(b.buffer.id());
  cache.drawArrays(GL_TRIANGLES, b.first[surface], b.count[surface]);
}

void FrameContext::drawQuad(int surface) {
  if (geometry_ != quads_.id()) bindGeometry(quads_.id());
  cache.drawArrays(GL_TRIANGLES, surface * 6, 6);
}

void FrameContext::drawSurfaces(const SurfaceProgram& p) {
  cache.useProgram(p.program.id());
  setViewProj(p.view_proj);
  if (p.texture >= 0) glUniform1i(p.texture, 0);
  int last_material = -1;
  for (int i : draw_order_) {
    const Surface& s = scene.surfaces[i];
    if (s.material != last_material) {
      bindMaterial(p, s.material);
      last_material = s.material;
    }
    drawSurface(i);
  }
}

void FrameContext::setViewProj(GLint location) const {
  const glm::mat4 vp(camera.gpu_view_proj);
  glUniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(vp));
}

void FrameContext::setLightUniforms(const SurfaceProgram& p, const int* lights_in, const float* weights,
                                    const float* windows) {
  for (int k = 0; k < p.light_count; ++k) {
    const Light& l = scene.lights[lights_in[k]];
    const glm::dvec3& pos = now.position(size_t(lights_in[k]));
    const bool spot = l.type == LightType::spot;
    const double w = weights ? weights[k] : 1.0;
    float* lp = &light_position_[k * 4];
    float* lc = &light_color_[k * 4];
    float* la = &light_atten_[k * 4];
    float* ld = &light_dir_[k * 4];
    const glm::vec3 gpu_pos = camera.toGpu(pos);
    lp[0] = gpu_pos.x, lp[1] = gpu_pos.y, lp[2] = gpu_pos.z, lp[3] = spot ? 1.f : 0.f;
    lc[0] = float(l.color.r * w), lc[1] = float(l.color.g * w), lc[2] = float(l.color.b * w);
    lc[3] = float(l.exponent);
    la[0] = float(l.attenuation.x), la[1] = float(l.attenuation.y), la[2] = float(l.attenuation.z);
    la[3] = spot ? float(std::cos(glm::radians(l.cutoff_deg))) : -2.f;
    ld[0] = float(l.direction.x), ld[1] = float(l.direction.y), ld[2] = float(l.direction.z);
    ld[3] = windows ? windows[k] : 0.f;
  }
  if (p.light_count == 0) return;
  glUniform4fv(p.light_position, p.light_count, light_position_.data());
  glUniform4fv(p.light_color, p.light_count, light_color_.data());
  glUniform4fv(p.light_atten, p.light_count, light_atten_.data());
  glUniform4fv(p.light_dir, p.light_count, light_dir_.data());
}

int FrameContext::appendClipRect(int surface, glm::dvec2 lo, glm::dvec2 hi, const PixelBox* tile) {
  const Surface& s = scene.surfaces[surface];
  PixelBox box;
  if (s.mesh || !pixelBoxOf(camera, target.width(), target.height(), s.quad, lo, hi, box)) {
    if (!tile) return -1;
    box = *tile;
  }
  // A tile's pass draws inside its tile only (see PlannedTile): so each
  // pixel takes a light that two tiles share once.
  if (tile) box = intersect(box, *tile);
  clip_rects_.push_back({true, box.x0, box.y0, std::max(box.x1 - box.x0, 0), std::max(box.y1 - box.y0, 0)});
  return int(clip_rects_.size()) - 1;
}

void FrameContext::drawClipRect(int rect, int surface) {
  // Left on for the next clipped pass (one glScissor each, not two toggles);
  // the loops turn it off after their last pass, and beginFrame before its clear.
  cache.setScissor(rect < 0 ? ScissorState{} : clip_rects_[rect]);
  drawSurface(surface);
}

bool FrameContext::mayUseLightBuffer() const {
  return desc.light_buffer && display.caps().half_float_target && !target.usesPbuffer();
}

const LightBuffer* FrameContext::lightBuffer(LightBufferUse use, const char* who, const char* fallback) {
  LightBuffer& b = light_buffers_[int(use)];
  if (light_buffer_tried_[int(use)]) return b ? &b : nullptr;
  light_buffer_tried_[int(use)] = true;
  if (!mayUseLightBuffer()) return nullptr;
  b.texture = genTexture();
  cache.bindNewTexture(0, b.texture.id());
  labelGlObject(GlObject::texture, b.texture.id(), "light buffer");
  setTextureSampling(GL_NEAREST, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, target.width(), target.height(), 0, GL_RGBA, GL_HALF_FLOAT_OES, nullptr);
  b.fbo = genFramebuffer();
  cache.bindNewFramebuffer(b.fbo.id());
  labelGlObject(GlObject::framebuffer, b.fbo.id(), "light buffer");
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, b.texture.id(), 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, target.depthRenderbuffer());
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  cache.bindFramebuffer(target.framebuffer());
  if (const GLenum e = allocationError(GlAlloc::light_buffer); e != GL_NO_ERROR || !complete) {
    warnings.push_back(std::string(who) + ": no half-float light buffer (" +
                       (e != GL_NO_ERROR ? glErrorString(e) : std::string("incomplete")) + "); " + fallback);
    b = LightBuffer{};
    return nullptr;
  }
  b.bytes = std::size_t(target.width()) * target.height() * 8;
  return &b;
}

Status FrameContext::drawScreenTexture(GLuint texture, bool pass) {
  if (!screen_program_) {
    auto p = buildProgram({"present.vert.glsl", "present.frag.glsl", "", 0, 0});
    if (!p) return p.error();
    screen_program_ = std::move(p.value());
    std::vector<float> v;
    const glm::vec2 corner[6] = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
    for (const glm::vec2& c : corner) appendVertex(v, glm::vec3(c * 2.f - 1.f, 0.f), glm::vec3(0, 0, 1), c, c);
    screen_quad_ = genBuffer();
    cache.bindArrayBuffer(screen_quad_.id());
    labelGlObject(GlObject::buffer, screen_quad_.id(), "screen quad");
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
    geometry_bytes_ += v.size() * sizeof(float);
  }
  cache.useProgram(screen_program_.id());
  glUniform1i(glGetUniformLocation(screen_program_.id(), "u_texture"), 0);
  cache.bindTexture(0, texture);
  bindGeometry(screen_quad_.id());
  if (!pass) {
    glDrawArrays(GL_TRIANGLES, 0, 6);  // no pass of the frame
    return {};
  }
  const bool recording = cache.recording();
  cache.setRecording(false);
  cache.drawArrays(GL_TRIANGLES, 0, 6);
  cache.setRecording(recording);
  return {};
}

Result<const SurfaceProgram*> useResolve(FrameContext& ctx, const LightBuffer& from, bool add) {
  auto rs = ctx.program({ProgramKind::resolve});
  if (!rs) return rs.error();
  const SurfaceProgram& p = **rs;
  StateCache& cache = ctx.cache;
  cache.setBlend(add ? BlendState{true, GL_ONE, GL_ONE} : BlendState{});
  cache.setDepth({true, GL_EQUAL, false});
  cache.useProgram(p.program.id());
  ctx.setViewProj(p.view_proj);
  glUniform1i(p.texture, 0);
  glUniform1i(p.light_texture, 1);
  glUniform2f(p.inv_size, 1.f / float(ctx.target.width()), 1.f / float(ctx.target.height()));
  cache.bindTexture(1, from.texture.id());
  return &p;
}

Status copyLightBuffer(FrameContext& ctx, const LightBuffer& from, bool add) {
  auto p = useResolve(ctx, from, add);
  if (!p) return p.error();
  glUniform3f((*p)->base_color, 1.f, 1.f, 1.f);
  ctx.cache.bindTexture(0, ctx.whiteTexture());
  for (int s : ctx.drawOrder()) ctx.drawSurface(s);
  return {};
}

Buffer uploadVertices(StateCache& cache, const std::vector<float>& data, const char* name) {
  Buffer b = genBuffer();
  cache.bindArrayBuffer(b.id());
  labelGlObject(GlObject::buffer, b.id(), name);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.empty() ? nullptr : data.data(),
               GL_STATIC_DRAW);
  return b;
}

}  // namespace lucent::render
