#pragma once
// Draws a Scene with one of the methods into a RenderTarget. Everything GPU
// side is built in create() from the CPU scene, so the frame loop neither
// compiles nor allocates, and so it can all be built again after the GL
// context is lost (rebuild()).
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "render/methods/renderer_desc.hpp"

#include "platform/display.hpp"
#include "platform/result.hpp"
#include "model/camera.hpp"
#include "gl/gl_object.hpp"
#include "gl/light_map.hpp"
#include "gl/light_shapes.hpp"
#include "lighting/method.hpp"
#include "lighting/planner.hpp"
#include "gl/render_target.hpp"
#include "model/scene.hpp"
#include "gl/state_cache.hpp"
#include "lighting/texgen.hpp"

namespace lucent::render {

class RendererCore;

class Renderer {
 public:
  // `scene` is kept by reference and must outlive the renderer; edits to it
  // between frames (light colours, positions) are seen by the next frame.
  // `display` must outlive it too.
  static Result<std::unique_ptr<Renderer>> create(Display& display, const Scene& scene,
                                                  const RendererDesc& desc = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders frame `frame` (orbiting lights move with it) with `method`.
  // Fails (ErrorKind::platform) once the GL context is lost: reset (GL_KHR or
  // GL_EXT_robustness reported it) or replaced (Display::recreateContext);
  // contextLost() then says so until rebuild().
  Status render(Method method, int frame);
  bool contextLost() const { return lost_; }
  // Draws the last frame over (0, 0, width, height) of `framebuffer` (0: the
  // window's or the app's default framebuffer), texel for texel when the
  // sizes match (nearest filtering otherwise), leaving blend, depth and
  // culling off. The caller then swaps (Display::swapBuffers or its own
  // eglSwapBuffers). Nothing to do when the frame is already on framebuffer
  // 0 (a window standing in for a failed FBO). Its first call compiles a
  // small program. Fails as render() does once the context is lost.
  Status present(int width, int height, GLuint framebuffer = 0);
  // What the driver reported, when a reset (not a replacement) was the cause.
  ContextReset lastReset() const { return last_reset_; }
  // Builds every GL resource again, on the display's current context, from
  // the CPU-side scene and descriptor: buffers, textures, light maps,
  // merged textures (re-merged on the next frame), programs, the target.
  // The next frame equals the one before the loss.
  Status rebuild();
  int rebuilds() const { return rebuilds_; }

  // The last frame, top row first (empty once the context is lost).
  Image readback();
  // Fragments rasterized by the last frame's draws, counted by replaying them
  // with additive one-level writes. Overwrites the target's contents.
  std::uint64_t countFragments(std::vector<std::uint8_t>* covered = nullptr);
  // Texture lookups of the frame countFragments last counted: each draw's
  // fragments times its program's texture2D calls per fragment.
  std::uint64_t texelFetches() const;

  const DrawCounters& frameCounters() const;
  // Passes of the last frame that a light-map method drew per pixel instead
  // (spot lights, lights too bright for 8-bit maps, curved pieces).
  std::uint64_t fallbackPasses() const;
  std::size_t textureBytes() const;
  std::size_t lightMapBytes() const;  // 2D maps, cookies, radial tables, volumes
  const LightMapCache* lightMaps() const;
  const LightShapeCache* lightShapes() const;
  // Whether accumulate summed in a half-float light buffer (else 8-bit +
  // headroom); known after the first accumulate frame.
  bool usesLightBuffer() const;
  const RenderTarget& target() const;
  // Frame target plus accumulate's half-float light buffer, when made.
  std::size_t targetBytes() const;
  // Vertex buffers: the scene's geometry, vertex's tessellation and the
  // last frame's batch quads (240 bytes a batched light).
  std::size_t bufferBytes() const;
  const CameraMatrices& camera() const;
  const RendererDesc& desc() const;  // as created (its zeros as given)
  // The plan of the last multi, merged or auto frame (null before one, and
  // after a rebuild).
  const Plan* lastPlan() const;
  // Surfaces merged (drawn into their textures) in the last frame.
  int mergesLastFrame() const;
  // Resident merged textures and whether they are half-float.
  std::size_t mergedBytes() const;
  bool mergedHalfFloat() const;
  // Whether `reference` runs in fragment highp (false: mediump, lower accuracy).
  bool referenceHighp() const;
  int lightsPerReferencePass() const;
  StateCache& cache();
  // What create() changed to fit the device (a texture downscaled past
  // MAX_TEXTURE_SIZE), one line each, for the app to report.
  const std::vector<std::string>& warnings() const;

 private:
  Renderer(Display& display, const Scene& scene, const RendererDesc& desc, std::unique_ptr<RendererCore> core);
  // Makes its context current again if another was; false once lost.
  bool makeCurrent();
  Display& display_;
  const Scene& scene_;
  RendererDesc desc_;
  std::unique_ptr<RendererCore> core_;
  bool lost_ = false;
  ContextReset last_reset_ = ContextReset::none;
  int rebuilds_ = 0;
};

}  // namespace lucent::render
