#pragma once
// The renderer's frame loop: one FrameContext (render/methods/frame_context.hpp)
// and a unit per method (render/methods/), all built on one GL context from
// the CPU-side scene and descriptor. Internal: the public Renderer
// (renderer.hpp) holds one and builds a fresh one on rebuild(), so nothing
// is left behind.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/methods/frame_context.hpp"
#include "render/methods/method_unit.hpp"
#include "render/renderer.hpp"

namespace lucent::render {

class RendererCore {
 public:
  // `scene` is kept by reference and must outlive the renderer; edits to it
  // between frames (light colours, positions) are seen by the next frame.
  static Result<std::unique_ptr<RendererCore>> create(Display& display, const Scene& scene,
                                                      const RendererDesc& desc = {});
  RendererCore(const RendererCore&) = delete;
  RendererCore& operator=(const RendererCore&) = delete;
  // The context token it was built under (platform/gl_context.hpp).
  std::uint64_t context() const { return context_; }

  // Renders frame `frame` (orbiting lights move with it) with `method`.
  Status render(Method method, int frame);
  // See Renderer::present.
  Status present(int width, int height, GLuint framebuffer);
  // The last frame, top row first.
  Image readback();
  // Fragments rasterized by the last frame's draws, counted by replaying them
  // with additive one-level writes. Overwrites the target's contents.
  std::uint64_t countFragments(std::vector<std::uint8_t>* covered = nullptr);
  // Texture lookups of the frame countFragments last counted: each draw's
  // fragments times its program's texture2D calls per fragment.
  std::uint64_t texelFetches() const { return texel_fetches_; }

  const DrawCounters& frameCounters() const { return ctx_.cache.counters(); }
  // Passes of the last frame that modulate or accumulate drew per pixel
  // instead (spot lights, lights too bright for 8-bit maps, curved pieces).
  std::uint64_t fallbackPasses() const { return ctx_.stats.fallback_passes; }
  std::size_t textureBytes() const { return ctx_.textureBytes(); }
  // 2D maps plus cookies, radial tables and volumes.
  std::size_t lightMapBytes() const { return ctx_.lights.bytes(); }
  const LightMapCache* lightMaps() const { return ctx_.lights.mapCache(); }
  const LightShapeCache* lightShapes() const { return ctx_.lights.shapeCache(); }
  // Whether a half-float light buffer was made (accumulate's sum, else 8-bit
  // + headroom; the reference's past one pass): known after their first frame.
  bool usesLightBuffer() const { return ctx_.usesLightBuffer(); }
  const RenderTarget& target() const { return ctx_.target; }
  // Frame target plus the half-float light buffers made (accumulate's, the reference's).
  std::size_t targetBytes() const { return ctx_.target.bytes() + ctx_.lightBufferBytes(); }
  // Vertex buffers: the scene's geometry, vertex's tessellation and the
  // last frame's batch quads.
  std::size_t bufferBytes() const { return ctx_.geometryBytes() + report().buffer_bytes; }
  const CameraMatrices& camera() const { return ctx_.camera; }
  const RendererDesc& desc() const { return ctx_.desc; }
  // The plan of the last multi, merged or auto frame (null before one).
  const Plan* lastPlan() const { return report().plan; }
  // Surfaces merged (drawn into their textures) in the last frame.
  int mergesLastFrame() const { return ctx_.stats.merges; }
  // Resident merged textures and whether they are half-float.
  std::size_t mergedBytes() const { return report().merged_bytes; }
  bool mergedHalfFloat() const { return report().merged_half; }
  // Whether `reference` runs in fragment highp (false: mediump, lower accuracy).
  bool referenceHighp() const { return ctx_.highp; }
  int lightsPerReferencePass() const { return ctx_.lights_per_pass; }
  StateCache& cache() { return ctx_.cache; }
  // What create() changed to fit the device (a texture downscaled past
  // MAX_TEXTURE_SIZE), one line each, for the app to report.
  const std::vector<std::string>& warnings() const { return ctx_.warnings; }

 private:
  RendererCore(Display& display, const Scene& scene, RenderTarget target, const RendererDesc& desc);
  Status init();
  // Every unit's report, merged.
  MethodReport report() const;

  std::uint64_t context_ = 0;
  FrameContext ctx_;
  // Made in init, in MethodUnitKind order; destroyed before the context.
  std::array<std::unique_ptr<MethodUnit>, kMethodUnitKinds> units_;
  std::uint64_t texel_fetches_ = 0;
  // present(): made on its first call.
};

}  // namespace lucent::render
