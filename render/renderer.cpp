#include "render/renderer_core.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "platform/gl_alloc.hpp"

namespace lucent::render {

RendererCore::RendererCore(Display& display, const Scene& scene, RenderTarget target, const RendererDesc& desc)
    : context_(currentContextToken()), ctx_(display, scene, std::move(target), desc) {}

Result<std::unique_ptr<RendererCore>> RendererCore::create(Display& display, const Scene& scene,
                                                           const RendererDesc& desc) {
  const int w = desc.width > 0 ? desc.width : kDefaultWidth;
  const int h = desc.height > 0 ? desc.height : kDefaultHeight;
  // Built on this display's context, whichever was current.
  if (Status s = display.makeCurrent(); !s) return s.error();
  auto target = RenderTarget::create(display, w, h);
  if (!target) return target.error();
  std::unique_ptr<RendererCore> r(new RendererCore(display, scene, std::move(target.value()), desc));
  if (Status s = r->init(); !s) return s.error();
  return Result<std::unique_ptr<RendererCore>>(std::move(r));
}

Status RendererCore::init() {
  if (Status st = ctx_.init(); !st) return st;
  for (int k = 0; k < kMethodUnitKinds; ++k) {
    auto unit = makeMethodUnit(MethodUnitKind(k), ctx_);
    if (!unit) return unit.error();
    units_[k] = std::move(unit.value());
  }
  if (GLenum e = glGetError(); e != GL_NO_ERROR) return platformError(glErrorString(e) + " while uploading the scene");
  return {};
}

MethodReport RendererCore::report() const {
  MethodReport r;
  for (const auto& unit : units_) unit->report(r);
  return r;
}

Status RendererCore::render(Method method, int frame) {
  ctx_.beginFrame();
  ctx_.now.update(frame);
  if (Status st = units_[int(methodInfo(method).unit)]->draw(method); !st) return st;
  ctx_.cache.setRecording(false);
  // Submit the frame. A loop that never swaps (headless, FBO only) would
  // otherwise leave it to the driver when to: llvmpipe queued frames
  // without bound, +1.3 GB resident over 20 000 frames in the soak run.
  glFlush();
  if (GLenum e = glGetError(); e != GL_NO_ERROR) return platformError(glErrorString(e) + " while rendering");
  return {};
}

Image RendererCore::readback() {
  ctx_.syncState();
  return ctx_.target.readback(ctx_.cache);
}

std::uint64_t RendererCore::countFragments(std::vector<std::uint8_t>* covered) {
  // Each draw adds one level per fragment; read back before any pixel could
  // pass 255 (a quad covers a pixel at most once per draw, or per piece of
  // a draw whose quads overlap: a batch's, RecordedDraw::piece).
  constexpr size_t kDrawsPerReadback = 250;
  ctx_.syncState();
  std::vector<RecordedDraw> draws;
  for (const RecordedDraw& d : ctx_.cache.recorded()) {
    if (d.piece <= 0) {
      draws.push_back(d);
      continue;
    }
    for (GLsizei at = 0; at < d.count; at += d.piece) {
      RecordedDraw p = d;
      p.first = d.first + at, p.count = std::min(d.piece, d.count - at), p.piece = 0;
      draws.push_back(p);
    }
  }
  const DrawCounters saved = ctx_.cache.counters();
  ctx_.cache.bindFramebuffer(ctx_.target.framebuffer());
  ctx_.cache.viewport(0, 0, ctx_.target.width(), ctx_.target.height());
  ctx_.cache.setDepth({false, GL_LESS, true});
  ctx_.cache.setBlend({true, GL_ONE, GL_ONE});
  ctx_.cache.useProgram(ctx_.countProgram().program.id());
  ctx_.setViewProj(ctx_.countProgram().view_proj);
  ctx_.bindGeometry(ctx_.triangles());
  std::uint64_t total = 0;
  texel_fetches_ = 0;
  std::vector<std::uint8_t> px(static_cast<size_t>(ctx_.target.width()) * ctx_.target.height() * 4);
  if (covered) covered->assign(px.size() / 4, 0);
  // Draws grouped by their program's lookups per fragment: each group's
  // fragments times that count are its texel fetches.
  std::vector<std::size_t> order(draws.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return draws[a].fetches < draws[b].fetches; });
  for (size_t start = 0; start < order.size();) {
    ctx_.cache.setScissor({});  // glClear is scissored too
    glClearColor(0.f, 0.f, 0.f, 0.f);
    glClear(GL_COLOR_BUFFER_BIT);
    const int fetches = draws[order[start]].fetches;
    size_t end = start;
    while (end < order.size() && end - start < kDrawsPerReadback && draws[order[end]].fetches == fetches) {
      const RecordedDraw& d = draws[order[end++]];
      if (d.buffer != ctx_.geometry()) ctx_.bindGeometry(d.buffer);
      ctx_.cache.setScissor(d.scissor);
      glDrawArrays(d.mode, d.first, d.count);
    }
    ctx_.cache.setScissor({});
    start = end;
    glReadPixels(0, 0, ctx_.target.width(), ctx_.target.height(), GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    std::uint64_t group = 0;
    for (size_t i = 0; i < px.size(); i += 4) group += px[i];
    total += group;
    texel_fetches_ += group * std::uint64_t(fetches);
    // GL rows are bottom-up; the mask is top row first like Image.
    if (covered)
      for (int y = 0; y < ctx_.target.height(); ++y)
        for (int x = 0; x < ctx_.target.width(); ++x)
          if (px[(static_cast<size_t>(y) * ctx_.target.width() + x) * 4])
            (*covered)[static_cast<size_t>(ctx_.target.height() - 1 - y) * ctx_.target.width() + x] = 1;
  }
  ctx_.cache.setCounters(saved);  // counting is not part of the frame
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
  if (ctx_.target.usesPbuffer()) {
    if (framebuffer == 0) return {};
    return platformError("present: the frame is on framebuffer 0 (its FBO could not be made); it cannot be drawn "
                         "into another framebuffer");
  }
  ctx_.syncState();
  ctx_.cache.bindFramebuffer(framebuffer);
  ctx_.cache.viewport(0, 0, width, height);
  ctx_.cache.setBlend({});
  ctx_.cache.setDepth({});
  ctx_.cache.setCull(false);
  // Not a pass of the frame.
  if (Status st = ctx_.drawScreenTexture(ctx_.target.colorTexture(), false); !st) return st;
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
std::size_t Renderer::bufferBytes() const { return core_->bufferBytes(); }
const CameraMatrices& Renderer::camera() const { return core_->camera(); }
const RendererDesc& Renderer::desc() const { return core_->desc(); }
const Plan* Renderer::lastPlan() const { return core_->lastPlan(); }
int Renderer::mergesLastFrame() const { return core_->mergesLastFrame(); }
std::size_t Renderer::mergedBytes() const { return core_->mergedBytes(); }
bool Renderer::mergedHalfFloat() const { return core_->mergedHalfFloat(); }
bool Renderer::referenceHighp() const { return core_->referenceHighp(); }
int Renderer::lightsPerReferencePass() const { return core_->lightsPerReferencePass(); }
StateCache& Renderer::cache() { return core_->cache(); }
const std::vector<std::string>& Renderer::warnings() const { return core_->warnings(); }

}  // namespace lucent::render
