#include "render/renderer_core.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "platform/gl_alloc.hpp"
#include "lighting/evaluator.hpp"
#include "gl/shader.hpp"
#include "model/surface_geometry.hpp"

namespace lucent::render {

namespace {

constexpr int kStride = kFloatsPerVertex * sizeof(float);
// Uniform vectors the reference fragment shader needs besides its lights.
constexpr int kReferenceFixedUniforms = 4;
constexpr int kReferenceUniformsPerLight = 4;

}  // namespace

RendererCore::RendererCore(Display& display, const Scene& scene, RenderTarget target)
    : display_(display), context_(currentContextToken()), scene_(scene), now_(scene), target_(std::move(target)) {}

namespace {
// The renderer whose state cache matches the GL state of this thread's
// context. Another renderer (or context) in between makes it stale.
thread_local const RendererCore* tCacheOwner = nullptr;
}  // namespace

RendererCore::~RendererCore() {
  if (tCacheOwner == this) tCacheOwner = nullptr;
}

void RendererCore::syncState() {
  if (tCacheOwner == this) return;
  cache_.reset();
  cache_.setFrameTarget(target_.framebuffer());
  tCacheOwner = this;
}

Result<std::unique_ptr<RendererCore>> RendererCore::create(Display& display, const Scene& scene,
                                                   const RendererDesc& desc) {
  const int w = desc.width > 0 ? desc.width : kDefaultWidth;
  const int h = desc.height > 0 ? desc.height : kDefaultHeight;
  // Built on this display's context, whichever was current.
  if (Status s = display.makeCurrent(); !s) return s.error();
  auto target = RenderTarget::create(display, w, h);
  if (!target) return target.error();
  std::unique_ptr<RendererCore> r(new RendererCore(display, scene, std::move(target.value())));
  if (Status s = r->init(desc); !s) return s.error();
  return Result<std::unique_ptr<RendererCore>>(std::move(r));
}

Result<RendererCore::SurfaceProgram> RendererCore::makeProgram(const ProgramKey& key) {
  const ProgramRow& row = programRow(key.kind);
  const double cookie_edge = key.spots > 0 && shapes_ ? cookieEdge(shapes_->desc().cookie_size) : 0;
  const Limits& limits = display_.caps().limits;
  auto prog = buildProgram({row.vertex, row.fragment, programDefines(key, highp_, cookie_edge),
                            limits.max_vertex_uniform_vectors, limits.max_fragment_uniform_vectors});
  if (!prog) return prog.error();
  SurfaceProgram p;
  p.program = std::move(prog.value());
  const GLuint id = p.program.id();
  cache_.setProgramFetches(id, fetchesPerFragment(key, highp_));
  for (const UniformSlot& u : uniformSlots())
    if (u.group & row.uniforms) p.*u.location = glGetUniformLocation(id, u.name);
  p.light_count = key.lights;
  if (row.light_samplers) {
    // Map (or table, volume) k on texture unit 1 + k, the cookies after
    // them, for good (unit 0 is the albedo).
    cache_.useProgram(id);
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

Status RendererCore::init(const RendererDesc& desc) {
  desc_ = desc;
  const Caps& caps = display_.caps();
  highp_ = caps.fragment_highp;
  tCacheOwner = nullptr;
  syncState();
  camera_ = cameraMatrices(scene_.camera, target_.width(), target_.height());
  if (target_.fboFailed())
    warnings_.push_back("frame target: the " + std::to_string(target_.width()) + "x" +
                        std::to_string(target_.height()) + " FBO could not be made (out of memory or incomplete); "
                        "rendering into a pbuffer");

  initGeometry();
  if (Status st = initTextures(desc); !st) return st;
  if (Status st = initPrograms(); !st) return st;
  if (Status s = initLightMethods(desc); !s) return s;

  if (GLenum e = glGetError(); e != GL_NO_ERROR)
    return platformError(glErrorString(e) + " while uploading the scene");
  return {};
}

void RendererCore::initGeometry() {
  const Caps& caps = display_.caps();
  // Geometry: each surface's triangles (a quad's two, a mesh piece's own)
  // in one buffer, and every surface's quad again for merges.
  std::vector<float> v, quads;
  surface_first_.clear();
  surface_count_.clear();
  for (const Surface& s : scene_.surfaces) {
    surface_first_.push_back(int(v.size() / kFloatsPerVertex));
    appendSurfaceVertices(v, s, camera_.origin);
    surface_count_.push_back(int(v.size() / kFloatsPerVertex) - surface_first_.back());
    appendQuadVertices(quads, s, camera_.origin, {0, 0}, {1, 1});
  }
  auto uploadStatic = [&](Buffer& b, const std::vector<float>& data) {
    b = genBuffer();
    cache_.bindArrayBuffer(b.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
                 data.empty() ? nullptr : data.data(), GL_STATIC_DRAW);
  };
  uploadStatic(vertices_, v);
  uploadStatic(quads_, quads);
  merged_.resize(scene_.surfaces.size());
  // Merged textures in half-float where they can be rendered to and filtered.
  merged_half_ = desc_.merged_f16 && caps.half_float_target &&
                 caps.hasExtension("GL_OES_texture_half_float_linear");

  draw_order_.resize(scene_.surfaces.size());
  std::iota(draw_order_.begin(), draw_order_.end(), 0);
  std::stable_sort(draw_order_.begin(), draw_order_.end(), [&](int a, int b) {
    return scene_.surfaces[a].material < scene_.surfaces[b].material;
  });
}

namespace {
GLint glWrap(Wrap w) { return w == Wrap::clamp ? GL_CLAMP_TO_EDGE : w == Wrap::mirror ? GL_MIRRORED_REPEAT : GL_REPEAT; }
}  // namespace

// Out of GPU memory for a texture: the same at half the size (a power of
// two stays one), down to 1x1, with a warning. `uploaded`: the size made.
Result<Texture> RendererCore::uploadTexture(const Image& first, Wrap ws, Wrap wt, const std::string& what,
                                            glm::vec2& uploaded) {
  Image smaller;
  const Image* img = &first;
  for (;;) {
    Texture t = genTexture();
    cache_.bindNewTexture(0, t.id());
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
    warnings_.push_back(what + ": GL_OUT_OF_MEMORY for its " + std::to_string(img->width) + "x" +
                        std::to_string(img->height) + " texture; uploaded at " + std::to_string(half.width) +
                        "x" + std::to_string(half.height));
    smaller = std::move(half);
    img = &smaller;
  }
}

Status RendererCore::initTextures(const RendererDesc& desc) {
  const Caps& caps = display_.caps();
  // Textures: a 1x1 white for untextured materials keeps one shader variant.
  glm::vec2 last_upload(1, 1);
  material_textures_.resize(scene_.materials.size());
  material_texture_sizes_.assign(scene_.materials.size(), glm::vec2(1, 1));
  const auto pow2 = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  for (size_t i = 0; i < scene_.materials.size(); ++i) {
    const Material& m = scene_.materials[i];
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
      warnings_.push_back((m.texture_path.empty() ? "material " + m.name : m.texture_path) + ": " +
                          std::to_string(img->width) + "x" + std::to_string(img->height) +
                          " is larger than this device's MAX_TEXTURE_SIZE " + std::to_string(maxSize) +
                          "; downscaled to " + std::to_string(resized.width) + "x" +
                          std::to_string(resized.height));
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

Status RendererCore::initPrograms() {
  const Caps& caps = display_.caps();
  // Programs. The reference uses what the device offers, in passes if needed.
  auto unlit = makeProgram({ProgramKind::unlit});
  if (!unlit) return unlit.error();
  unlit_ = std::move(unlit.value());
  auto count = makeProgram({ProgramKind::count});
  if (!count) return count.error();
  count_ = std::move(count.value());

  const int available =
      (caps.limits.max_fragment_uniform_vectors - kReferenceFixedUniforms) / kReferenceUniformsPerLight;
  lights_per_pass_ = std::clamp(available, 1, kMaxLightsPerPass);
  all_lights_.resize(scene_.lights.size());
  std::iota(all_lights_.begin(), all_lights_.end(), 0);
  light_position_.assign(static_cast<size_t>(kMaxLightsPerPass) * 4, 0.f);
  light_color_ = light_atten_ = light_dir_ = light_position_;
  return {};
}

void appendVertex(std::vector<float>& out, const glm::vec3& p, const glm::vec3& n, const glm::vec2& uv,
                  const glm::vec2& ab) {
  out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y, ab.x, ab.y});
}

void appendQuadVertices(std::vector<float>& out, const Surface& s, const glm::dvec3& origin, glm::dvec2 lo,
                        glm::dvec2 hi) {
  const Quad& q = s.quad;
  const glm::vec3 n(quadNormal(q));
  const glm::dvec2 corners[6] = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}};
  for (const glm::dvec2& ab : corners)
    appendVertex(out, glm::vec3(q.origin - origin + ab.x * q.u + ab.y * q.v), n, glm::vec2(ab * s.uv_scale), glm::vec2(ab));
}

void appendSurfaceVertices(std::vector<float>& out, const Surface& s, const glm::dvec3& origin) {
  if (!s.mesh) {
    appendQuadVertices(out, s, origin, {0, 0}, {1, 1});
    return;
  }
  const QuadParams qp = quadParams(s.quad);
  for (const MeshVertex& mv : s.mesh->vertices)
    appendVertex(out, glm::vec3(glm::dvec3(mv.position) - origin), mv.normal, mv.uv, glm::vec2(paramsOf(s.quad, qp, glm::dvec3(mv.position))));
}

void RendererCore::bindGeometry(GLuint buffer) {
  cache_.bindArrayBuffer(buffer);
  glEnableVertexAttribArray(kAttribPosition);
  glEnableVertexAttribArray(kAttribNormal);
  glEnableVertexAttribArray(kAttribUv);
  glEnableVertexAttribArray(kAttribAb);
  glVertexAttribPointer(kAttribPosition, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glVertexAttribPointer(kAttribNormal, 3, GL_FLOAT, GL_FALSE, kStride,
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glVertexAttribPointer(kAttribUv, 2, GL_FLOAT, GL_FALSE, kStride,
                        reinterpret_cast<const void*>(6 * sizeof(float)));
  glVertexAttribPointer(kAttribAb, 2, GL_FLOAT, GL_FALSE, kStride,
                        reinterpret_cast<const void*>(8 * sizeof(float)));
}

void RendererCore::beginFrame() {
  syncState();
  merges_ = 0;
  cache_.resetCounters();
  cache_.clearRecording();
  cache_.setRecording(true);
  cache_.bindFramebuffer(target_.framebuffer());
  cache_.viewport(0, 0, target_.width(), target_.height());
  cache_.setDepth({true, GL_LESS, true});  // depth writes must be on to clear
  cache_.setScissor({});  // and the scissor off (a frame cut short by an error may leave it on)
  glClearColor(0.f, 0.f, 0.f, 1.f);
  glClearDepthf(1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  bindGeometry(vertices_.id());
  fallback_passes_ = 0;
}

void RendererCore::bindMaterial(const SurfaceProgram& p, int material) {
  const Material& m = scene_.materials[material];
  const GLuint tex = material_textures_[material] ? material_textures_[material].id() : white_.id();
  cache_.bindTexture(0, tex);
  if (p.texture_size >= 0)
    glUniform2f(p.texture_size, material_texture_sizes_[material].x, material_texture_sizes_[material].y);
  if (p.base_color >= 0)
    glUniform3f(p.base_color, float(m.base_color.r), float(m.base_color.g), float(m.base_color.b));
}

void RendererCore::drawSurface(int surface) {
  const GLuint bound = cache_.arrayBuffer();
  if (bound == tessellated_.id() && tessellated_) {
    cache_.drawArrays(GL_TRIANGLES, tess_first_[surface], tess_count_[surface]);
    return;
  }
  // A clip buffer or the quads left bound are not the surface's triangles.
  if (bound != vertices_.id()) bindGeometry(vertices_.id());
  cache_.drawArrays(GL_TRIANGLES, surface_first_[surface], surface_count_[surface]);
}

void RendererCore::drawQuad(int surface) {
  if (cache_.arrayBuffer() != quads_.id()) bindGeometry(quads_.id());
  cache_.drawArrays(GL_TRIANGLES, surface * 6, 6);
}

void RendererCore::drawSurfaces(const SurfaceProgram& p) {
  cache_.useProgram(p.program.id());
  setViewProj(p.view_proj);
  if (p.texture >= 0) glUniform1i(p.texture, 0);
  int lastMaterial = -1;
  for (int i : draw_order_) {
    const Surface& s = scene_.surfaces[i];
    if (s.material != lastMaterial) {
      bindMaterial(p, s.material);
      lastMaterial = s.material;
    }
    drawSurface(i);
  }
}

Result<const RendererCore::SurfaceProgram*> RendererCore::program(const ProgramKey& key) {
  if (auto it = programs_.find(key); it != programs_.end()) return &it->second;
  Result<SurfaceProgram> p = makeProgram(key);
  if (!p) return p.error();
  return &programs_.emplace(key, std::move(p.value())).first->second;
}

void RendererCore::setViewProj(GLint location) const {
  const glm::mat4 vp(camera_.gpu_view_proj);
  glUniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(vp));
}

void RendererCore::setLightUniforms(const SurfaceProgram& p, const int* lights,
                                const float* weights) {
  for (int k = 0; k < p.light_count; ++k) {
    const Light& l = scene_.lights[lights[k]];
    const glm::dvec3& pos = now_.position(size_t(lights[k]));
    const bool spot = l.type == LightType::spot;
    const double w = weights ? weights[k] : 1.0;
    float* lp = &light_position_[k * 4];
    float* lc = &light_color_[k * 4];
    float* la = &light_atten_[k * 4];
    float* ld = &light_dir_[k * 4];
    const glm::vec3 gpu_pos = camera_.toGpu(pos);
    lp[0] = gpu_pos.x, lp[1] = gpu_pos.y, lp[2] = gpu_pos.z, lp[3] = spot ? 1.f : 0.f;
    lc[0] = float(l.color.r * w), lc[1] = float(l.color.g * w), lc[2] = float(l.color.b * w);
    lc[3] = float(l.exponent);
    la[0] = float(l.attenuation.x), la[1] = float(l.attenuation.y), la[2] = float(l.attenuation.z);
    la[3] = spot ? float(std::cos(glm::radians(l.cutoff_deg))) : -2.f;
    ld[0] = float(l.direction.x), ld[1] = float(l.direction.y), ld[2] = float(l.direction.z);
    ld[3] = 0.f;
  }
  if (p.light_count == 0) return;
  glUniform4fv(p.light_position, p.light_count, light_position_.data());
  glUniform4fv(p.light_color, p.light_count, light_color_.data());
  glUniform4fv(p.light_atten, p.light_count, light_atten_.data());
  glUniform4fv(p.light_dir, p.light_count, light_dir_.data());
}

Status RendererCore::drawLitPasses(ProgramKind kind, int per_pass) {
  // Pass 0 writes ambient plus its lights; later passes add theirs on the
  // same fragments (one 8-bit rounding per extra pass).
  const int n = static_cast<int>(scene_.lights.size());
  for (int first = 0; first == 0 || first < n; first += per_pass) {
    auto p = program({kind, std::min(per_pass, n - first)});
    if (!p) return p.error();
    if (first == 0) {
      cache_.setBlend({});
      cache_.setDepth({true, GL_LESS, true});
    } else {
      cache_.setBlend({true, GL_ONE, GL_ONE});
      cache_.setDepth({true, GL_EQUAL, false});
    }
    cache_.useProgram((*p)->program.id());
    const glm::dvec3 amb = first == 0 ? scene_.ambient : glm::dvec3(0);
    glUniform3f((*p)->ambient, float(amb.r), float(amb.g), float(amb.b));
    setLightUniforms(**p, all_lights_.data() + first);
    drawSurfaces(**p);
  }
  return {};
}

Status RendererCore::render(Method method, int frame) {
  beginFrame();
  now_.update(frame);
  Status st;
  switch (method) {
    case Method::unlit:
      cache_.setBlend({});
      drawSurfaces(unlit_);
      break;
    case Method::reference:
      st = drawLitPasses(ProgramKind::reference, lights_per_pass_);
      break;
    case Method::reference_mediump:
      st = drawLitPasses(ProgramKind::reference_mediump, lights_per_pass_);
      break;
    case Method::multi:
    case Method::merged:
    case Method::automatic:
    case Method::radial:
    case Method::volume:
      st = renderPlanned(method);
      break;
    case Method::modulate:
      st = renderModulate();
      break;
    case Method::accumulate:
      st = renderAccumulate();
      break;
    case Method::vertex:
      st = renderVertex();
      break;
  }
  if (!st) return st;
  cache_.setRecording(false);
  // Submit the frame. A loop that never swaps (headless, FBO only) would
  // otherwise leave it to the driver when to: llvmpipe queued frames
  // without bound, +1.3 GB resident over 20 000 frames in the soak run.
  glFlush();
  if (GLenum e = glGetError(); e != GL_NO_ERROR)
    return platformError(glErrorString(e) + " while rendering");
  return {};
}

Image RendererCore::readback() {
  syncState();
  return target_.readback(cache_);
}

std::uint64_t RendererCore::countFragments(std::vector<std::uint8_t>* covered) {
  // Each draw adds one level per fragment; read back before any pixel could
  // pass 255 (a quad covers a pixel at most once per draw).
  constexpr size_t kDrawsPerReadback = 250;
  syncState();
  const std::vector<RecordedDraw> draws = cache_.recorded();
  const DrawCounters saved = cache_.counters();
  cache_.bindFramebuffer(target_.framebuffer());
  cache_.viewport(0, 0, target_.width(), target_.height());
  cache_.setDepth({false, GL_LESS, true});
  cache_.setBlend({true, GL_ONE, GL_ONE});
  cache_.useProgram(count_.program.id());
  setViewProj(count_.view_proj);
  bindGeometry(vertices_.id());
  std::uint64_t total = 0;
  texel_fetches_ = 0;
  std::vector<std::uint8_t> px(static_cast<size_t>(target_.width()) * target_.height() * 4);
  if (covered) covered->assign(px.size() / 4, 0);
  // Draws grouped by their program's lookups per fragment: each group's
  // fragments times that count are its texel fetches.
  std::vector<std::size_t> order(draws.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return draws[a].fetches < draws[b].fetches; });
  for (size_t start = 0; start < order.size();) {
    cache_.setScissor({});  // glClear is scissored too
    glClearColor(0.f, 0.f, 0.f, 0.f);
    glClear(GL_COLOR_BUFFER_BIT);
    const int fetches = draws[order[start]].fetches;
    size_t end = start;
    while (end < order.size() && end - start < kDrawsPerReadback && draws[order[end]].fetches == fetches) {
      const RecordedDraw& d = draws[order[end++]];
      if (d.buffer != cache_.arrayBuffer()) bindGeometry(d.buffer);
      cache_.setScissor(d.scissor);
      glDrawArrays(d.mode, d.first, d.count);
    }
    cache_.setScissor({});
    start = end;
    glReadPixels(0, 0, target_.width(), target_.height(), GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    std::uint64_t group = 0;
    for (size_t i = 0; i < px.size(); i += 4) group += px[i];
    total += group;
    texel_fetches_ += group * std::uint64_t(fetches);
    // GL rows are bottom-up; the mask is top row first like Image.
    if (covered)
      for (int y = 0; y < target_.height(); ++y)
        for (int x = 0; x < target_.width(); ++x)
          if (px[(static_cast<size_t>(y) * target_.width() + x) * 4])
            (*covered)[static_cast<size_t>(target_.height() - 1 - y) * target_.width() + x] = 1;
  }
  cache_.setCounters(saved);  // counting is not part of the frame
  return total;
}

}  // namespace lucent::render

namespace lucent::render {

// The public handle: a RendererCore and what rebuilding one needs.

Renderer::Renderer(Display& display, const Scene& scene, const RendererDesc& desc, std::unique_ptr<RendererCore> core)
    : display_(display), scene_(scene), desc_(desc), core_(std::move(core)) {}

Result<std::unique_ptr<Renderer>> Renderer::create(Display& display, const Scene& scene, const RendererDesc& desc) {
  auto core = RendererCore::create(display, scene, desc);
  if (!core) return core.error();
  return std::unique_ptr<Renderer>(new Renderer(display, scene, desc, std::move(core.value())));
}

Renderer::~Renderer() {
  // Its names are deleted only while their context is current: make it so
  // when another display's context is (a lost one's are dropped regardless).
  if (core_ && currentContextToken() != core_->context()) (void)display_.makeCurrent();
}

Status Renderer::present(int width, int height, GLuint framebuffer) {
  if (!makeCurrent()) return platformError("the GL context this renderer was built on is gone; rebuild() before present()");
  return core_->present(width, height, framebuffer);
}

Status RendererCore::present(int width, int height, GLuint framebuffer) {
  if (width < 1 || height < 1) return usageError("present: the viewport must be at least 1x1");
  if (target_.usesPbuffer()) {
    if (framebuffer == 0) return {};
    return platformError("present: the frame is on framebuffer 0 (its FBO could not be made); it cannot be drawn "
                         "into another framebuffer");
  }
  syncState();
  if (!present_program_) {
    auto p = buildProgram({"present.vert.glsl", "present.frag.glsl", "", 0, 0});
    if (!p) return p.error();
    present_program_ = std::move(p.value());
    std::vector<float> v;
    const glm::vec2 corner[6] = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
    for (const glm::vec2& c : corner)
      appendVertex(v, glm::vec3(c * 2.f - 1.f, 0.f), glm::vec3(0, 0, 1), c, c);
    present_quad_ = genBuffer();
    cache_.bindArrayBuffer(present_quad_.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  }
  cache_.bindFramebuffer(framebuffer);
  cache_.viewport(0, 0, width, height);
  cache_.setBlend({});
  cache_.setDepth({});
  cache_.setCull(false);
  cache_.useProgram(present_program_.id());
  glUniform1i(glGetUniformLocation(present_program_.id(), "u_texture"), 0);
  cache_.bindTexture(0, target_.colorTexture());
  bindGeometry(present_quad_.id());
  // Not through the cache's drawArrays: presenting is no pass of the frame.
  glDrawArrays(GL_TRIANGLES, 0, 6);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    return platformError("present: " + glErrorString(e));
  return {};
}

Status Renderer::render(Method method, int frame) {
  if (makeCurrent()) {
    if (const ContextReset r = display_.resetStatus(); r != ContextReset::none) {
      lost_ = true;
      last_reset_ = r;
    }
  }
  if (!lost_) {
    Status st = core_->render(method, frame);
    if (st) return st;
    // A reset during the frame shows as its GL errors: report it as one.
    const ContextReset r = display_.resetStatus();
    if (r == ContextReset::none) return st;
    lost_ = true;
    last_reset_ = r;
  }
  const std::string why = last_reset_ != ContextReset::none
                              ? std::string("the GL context was reset (") + contextResetName(last_reset_) + ")"
                              : std::string("the GL context this renderer was built on is gone");
  return platformError(why + "; recreate the context (Display::recreateContext) and call Renderer::rebuild()");
}

Status Renderer::rebuild() {
  auto core = RendererCore::create(display_, scene_, desc_);
  if (!core) return core.error();
  core_ = std::move(core.value());  // the old core's names belong to the lost context: dropped
  lost_ = false;
  last_reset_ = ContextReset::none;
  ++rebuilds_;
  return {};
}

bool Renderer::makeCurrent() {
  if (!lost_ && currentContextToken() != core_->context()) (void)display_.makeCurrent();
  if (!lost_ && currentContextToken() != core_->context()) lost_ = true;
  return !lost_;
}

// Another renderer's display may have been made current since the frame.
Image Renderer::readback() { return makeCurrent() ? core_->readback() : Image(); }
std::uint64_t Renderer::countFragments(std::vector<std::uint8_t>* covered) {
  return makeCurrent() ? core_->countFragments(covered) : 0;
}
std::uint64_t Renderer::texelFetches() const { return core_->texelFetches(); }
const DrawCounters& Renderer::frameCounters() const { return core_->frameCounters(); }
std::uint64_t Renderer::fallbackPasses() const { return core_->fallbackPasses(); }
std::size_t Renderer::textureBytes() const { return core_->textureBytes(); }
std::size_t Renderer::lightMapBytes() const { return core_->lightMapBytes(); }
const LightMapCache* Renderer::lightMaps() const { return core_->lightMaps(); }
const LightShapeCache* Renderer::lightShapes() const { return core_->lightShapes(); }
bool Renderer::usesLightBuffer() const { return core_->usesLightBuffer(); }
const RenderTarget& Renderer::target() const { return core_->target(); }
std::size_t Renderer::targetBytes() const { return core_->targetBytes(); }
const CameraMatrices& Renderer::camera() const { return core_->camera(); }
const Plan* Renderer::lastPlan() const { return core_->lastPlan(); }
int Renderer::mergesLastFrame() const { return core_->mergesLastFrame(); }
std::size_t Renderer::mergedBytes() const { return core_->mergedBytes(); }
bool Renderer::mergedHalfFloat() const { return core_->mergedHalfFloat(); }
bool Renderer::referenceHighp() const { return core_->referenceHighp(); }
int Renderer::lightsPerReferencePass() const { return core_->lightsPerReferencePass(); }
StateCache& Renderer::cache() { return core_->cache(); }
const std::vector<std::string>& Renderer::warnings() const { return core_->warnings(); }

}  // namespace lucent::render
