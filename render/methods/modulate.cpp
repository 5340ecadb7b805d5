// modulate: the albedo drawn once, then each light's map multiplied in
// (docs/architecture.md, "Methods"), with dynamic range compression.
#include <algorithm>
#include <cmath>

#include <glm/gtc/type_ptr.hpp>

#include "render/methods/map_lights.hpp"

namespace lucent::render {

namespace {

class Modulate final : public MapLights {
 public:
  using MapLights::MapLights;

  Status draw(Method) override {
    ctx_.lights.ensureMaps();
    placeLights();
    // Base pass at full albedo.
    ctx_.cache.setBlend({});
    ctx_.cache.setDepth({true, GL_LESS, true});
    ctx_.drawSurfaces(ctx_.unlitProgram());
    // Each light multiplies: dst = dst * src.
    ctx_.cache.setBlend({true, GL_ZERO, GL_SRC_COLOR});
    ctx_.cache.setDepth({true, GL_EQUAL, false});
    // The light-map program's view-projection and sampler, once a frame
    // (a program keeps its uniforms while others are bound).
    const SurfaceProgram& lm = *lightmap_;
    ctx_.cache.useProgram(lm.program.id());
    ctx_.setViewProj(lm.view_proj);
    glUniform1i(lm.map, 0);
    for (int s : ctx_.drawOrder()) {
      const int n = lightsReaching(s);
      // Dynamic range compression: with n factors, a floor f = ambient^(1/n)
      // keeps unlit areas at exactly ambient, and a light alone at a pixel is
      // scaled by 1/f^(n-1) so that there f^(n-1) * (f + I') = ambient + I.
      // Exact where at most one light reaches a pixel, up to the clamp at 1
      // (which comes sooner as n grows); overlaps multiply instead of adding.
      glm::vec3 floor, scale(1.f);
      for (int c = 0; c < 3; ++c) {
        const double a = ctx_.scene.ambient[c];
        const double f = n > 0 ? std::pow(a, 1.0 / n) : a;
        floor[c] = float(f);
        if (n > 1) scale[c] = float(1.0 / std::pow(std::max(f, 1e-3), n - 1));
      }
      ctx_.cache.useProgram(lm.program.id());  // a per-pixel pass may have bound another
      if (n == 0) {
        if (floor == glm::vec3(1.f)) continue;  // multiplying by 1
        useConstantLight(floor);
        ctx_.drawSurface(s);
        continue;
      }
      glUniform3fv(lm.floor, 1, glm::value_ptr(floor));
      drawMapLights(s, scale, false);
      if (Status st = drawPixelLights(s, floor, scale); !st) return st;
    }
    return {};
  }
};

}  // namespace

Result<std::unique_ptr<MethodUnit>> makeModulate(FrameContext& ctx) { return makeMapLightsUnit<Modulate>(ctx); }

}  // namespace lucent::render
