// reference and reference_mediump: the per-pixel evaluation of the lighting
// contract (docs/architecture.md, "The lighting contract"), in as many
// passes as the device's uniforms need; every other method is measured
// against it.
#include <algorithm>

#include "render/methods/frame_context.hpp"
#include "render/methods/lit_passes.hpp"
#include "render/methods/method_unit.hpp"

namespace lucent::render {

Status drawLitPasses(FrameContext& ctx, ProgramKind kind, int per_pass) {
  // One 8-bit rounding per extra pass.
  const int n = static_cast<int>(ctx.scene.lights.size());
  for (int first = 0; first == 0 || first < n; first += per_pass) {
    auto p = ctx.program({kind, std::min(per_pass, n - first)});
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
    return drawLitPasses(ctx_, method == Method::reference_mediump ? ProgramKind::reference_mediump
                                                                   : ProgramKind::reference,
                         ctx_.lights_per_pass);
  }
};

}  // namespace

Result<std::unique_ptr<MethodUnit>> makeReference(FrameContext& ctx) {
  return std::unique_ptr<MethodUnit>(std::make_unique<Reference>(ctx));
}

}  // namespace lucent::render
