// vertex: the lighting contract evaluated per vertex of quads split N x N
// (mesh pieces as they are), interpolated across each triangle.
#include <algorithm>

#include "model/surface_geometry.hpp"
#include "render/methods/frame_context.hpp"
#include "render/methods/lit_passes.hpp"
#include "render/methods/method_unit.hpp"

namespace lucent::render {

namespace {

constexpr int kVertexFixedUniforms = 8;  // view-projection, ambient, slack
constexpr int kUniformsPerLight = 4;

class Vertex final : public MethodUnit {
 public:
  explicit Vertex(FrameContext& ctx) : MethodUnit(ctx) {
    const Limits& limits = ctx.display.caps().limits;
    lights_per_pass_ = std::clamp((limits.max_vertex_uniform_vectors - kVertexFixedUniforms) / kUniformsPerLight, 1,
                                  FrameContext::kMaxLightsPerPass);
  }

  void report(MethodReport& r) const override { r.buffer_bytes += tessellated_bytes_; }

  Status draw(Method) override {
    // Made on first use: a copy of every mesh piece and N x N quads for
    // each quad, which a renderer that never draws vertex need not hold.
    if (!tessellated_.buffer) tessellate();
    // drawSurface binds the buffer in use when another is bound.
    ctx_.useSurfaces(&tessellated_);
    Status st = drawLitPasses(ctx_, ProgramKind::vertex, lights_per_pass_);
    ctx_.useSurfaces(nullptr);
    return st;
  }

 private:
  void tessellate() {
    const int n = ctx_.desc.tessellate > 0 ? ctx_.desc.tessellate : RendererDesc::kDefaultTessellation;
    std::vector<float> v;
    for (const Surface& s : ctx_.scene.surfaces) {
      tessellated_.first.push_back(int(v.size() / kFloatsPerVertex));
      if (s.mesh) {
        appendSurfaceVertices(v, s, ctx_.camera.origin);
      } else {
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i)
            appendQuadVertices(v, s, ctx_.camera.origin, glm::dvec2(i, j) / double(n),
                               glm::dvec2(i + 1, j + 1) / double(n));
      }
      tessellated_.count.push_back(int(v.size() / kFloatsPerVertex) - tessellated_.first.back());
    }
    tessellated_.buffer = uploadVertices(ctx_.cache, v, "vertex: tessellated quads");
    tessellated_bytes_ = v.size() * sizeof(float);
  }

  SurfaceBuffer tessellated_;
  std::size_t tessellated_bytes_ = 0;
  int lights_per_pass_ = 1;
};

}  // namespace

Result<std::unique_ptr<MethodUnit>> makeVertex(FrameContext& ctx) {
  return std::unique_ptr<MethodUnit>(std::make_unique<Vertex>(ctx));
}

}  // namespace lucent::render
