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

struct RendererDesc {
  int width = 0;   // 0: 800
  int height = 0;  // 0: 480
  LightMapDesc maps;  // modulate and accumulate
  int tessellate = 0;  // vertex: quads split N x N; 0: kDefaultTessellation
  // accumulate's headroom. Adaptive (default): each surface stores k * E
  // with k = 1 / (its estimated peak E), within [1/2, 16], so its lights use
  // the whole 8-bit range. Otherwise a fixed k: 1/2 (2x overbright through
  // GL_DST_COLOR, GL_SRC_COLOR) or 1 (GL_DST_COLOR, GL_ZERO).
  enum class Headroom { adaptive, overbright_2x, none };
  Headroom headroom = Headroom::adaptive;
  // accumulate sums light in a half-float light buffer where the device can
  // render to one (EXT_color_buffer_half_float); headroom then is not needed.
  bool light_buffer = true;
  // multi, merged and auto (the planner): light passes per surface (0:
  // kDefaultBudget), lights per multi pass (0: kMaxMultiLights), merged
  // textures' memory (0: kDefaultMergeBudgetBytes), footprint clipping.
  int budget = 0;
  int lights_per_pass = 0;
  std::size_t merge_budget_bytes = 0;
  bool clip = true;
  double error_target = 0;  // auto: see PlanDesc
  // Merged textures (irradiance) in RGBA16F where EXT_color_buffer_half_float
  // and OES_texture_half_float_linear allow, else RGBA8 holding E / 2.
  bool merged_f16 = true;
  double merged_texels_per_height = 0;  // see PlanDesc
  // Textures larger than this per side are downscaled with a warning; 0:
  // the device's MAX_TEXTURE_SIZE (a smaller value stands in for a smaller device).
  int max_texture_size = 0;
  // Cookies, radial tables and volumes (gl/light_shapes.hpp).
  ShapeDesc shapes;
  // Falloff volumes for curved pieces where OES_texture_3D exists (the
  // planned methods; `volume` itself uses them regardless).
  bool volumes = true;
  // radial and volume: Lambert's term per vertex (interpolated) instead of
  // per fragment from the interpolated normal.
  bool lambert_per_vertex = false;
  static constexpr float kMergedHeadroom8 = 2.f;
  static constexpr int kDefaultTessellation = 8;
};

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
  const CameraMatrices& camera() const;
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
