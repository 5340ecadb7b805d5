// reference and reference_mediump: the per-pixel evaluation of the lighting
// contract (docs/architecture.md, "The lighting contract"), in as many
// passes as the device's uniforms need; every other method is measured
// against it. Past one pass they are summed in a half-float light buffer
// where the device has one (docs/accuracy.md, "The reference's passes").
#include <algorithm>
#include <cmath>

#include "render/methods/frame_context.hpp"
#include "render/methods/lit_passes.hpp"
#include "render/methods/method_unit.hpp"

namespace lucent::render {

Status drawLitPasses(FrameContext& ctx, ProgramKind kind, int per_pass, int begin, int end) {
  // One 8-bit rounding per extra pass (in the frame).
  const int n = end < 0 ? static_cast<int>(ctx.scene.lights.size()) : end;
  for (int first = begin; first == begin || first < n; first += per_pass) {
    auto p = ctx.program({kind, std::max(std::min(per_pass, n - first), 0)});
    if (!p) return p.error();
    if (first == 0) {
      ctx.cache.setBlend({});
      ctx.cache.setDepth({true, GL_LESS, true});
    } else {
      ctx.cache.setBlend({true, GL_ONE, GL_ONE});
      ctx.cache.setDepth({true, GL_EQUAL, false});
    }
    ctx.cache.useProgram((*p)->program.id());
    const glm::dvec3 amb = first == 0 ? ctx.scene.ambient : glm::dvec3(0);
    glUniform3f((*p)->ambient, float(amb.r), float(amb.g), float(amb.b));
    ctx.setLightUniforms(**p, ctx.allLights().data() + first);
    ctx.drawSurfaces(**p);
  }
  return {};
}

namespace {

class Reference final : public MethodUnit {
 public:
  using MethodUnit::MethodUnit;
  Status draw(Method method) override {
    const ProgramKind kind = method == Method::reference_mediump ? ProgramKind::reference_mediump : ProgramKind::reference;
    const int n = static_cast<int>(ctx_.scene.lights.size()), per_pass = ctx_.lights_per_pass;
    const int passes = (n + per_pass - 1) / per_pass;
    // One pass rounds once, wherever it is drawn. Past one, each pass's
    // 8-bit rounding adds up, and a pass's light below half a level is lost
    // whole: 20 000 dim lights in 625 passes drew a floor 5 levels under the
    // CPU evaluator.
    const LightBuffer* sum =
        passes > 1 ? ctx_.lightBuffer(LightBufferUse::sum, "reference", "summing its passes in the 8-bit framebuffer") : nullptr;
    if (!sum) return drawLitPasses(ctx_, kind, per_pass);
    // Half floats round too (2^-11 of the sum a pass): over many passes
    // they are summed in groups of about sqrt(passes), each group added to
    // the total once (625 passes: 2 levels under the CPU evaluator summed in
    // one buffer, 1 in groups).
    const LightBuffer* group =
        passes > kGroupedPasses ? ctx_.lightBuffer(LightBufferUse::group, "reference", "summing its passes in one half-float buffer") : nullptr;
    StateCache& cache = ctx_.cache;
    cache.setLightTarget(sum->fbo.id(), group ? group->fbo.id() : ~0u);
    const int lights_a_group = group ? int(std::ceil(std::sqrt(double(passes)))) * per_pass : n;
    for (int begin = 0; begin < n; begin += lights_a_group) {
      cache.bindFramebuffer((group ? group : sum)->fbo.id());
      glClearColor(0.f, 0.f, 0.f, 0.f);
      glClear(GL_COLOR_BUFFER_BIT);  // depth is shared and already cleared
      if (Status st = drawLitPasses(ctx_, kind, per_pass, begin, std::min(begin + lights_a_group, n)); !st) return st;
      if (!group) break;
      // The group's sum added to the total (cleared by the first group),
      // once a pixel: over the window, not the surfaces.
      cache.bindFramebuffer(sum->fbo.id());
      if (begin == 0) glClear(GL_COLOR_BUFFER_BIT);
      cache.setBlend({true, GL_ONE, GL_ONE});
      cache.setDepth({});
      if (Status st = ctx_.drawScreenTexture(group->texture.id(), true); !st) return st;
    }
    // albedo x E is summed already: copied with a white albedo, clamped once.
    cache.bindFramebuffer(ctx_.target.framebuffer());
    return copyLightBuffer(ctx_, *sum, false);
  }

 private:
  static constexpr int kGroupedPasses = 16;
};

}  // namespace

Result<std::unique_ptr<MethodUnit>> makeReference(FrameContext& ctx) {
  return std::unique_ptr<MethodUnit>(std::make_unique<Reference>(ctx));
}

}  // namespace lucent::render
