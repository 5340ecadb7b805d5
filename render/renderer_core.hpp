#pragma once
// The renderer's state and methods, all built on one GL context from the
// CPU-side scene and descriptor. Internal: the public Renderer (renderer.hpp)
// holds one and builds a fresh one on rebuild(), so nothing is left behind.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "render/renderer.hpp"

#include "platform/display.hpp"
#include "platform/result.hpp"
#include "model/camera.hpp"
#include "gl/gl_object.hpp"
#include "gl/light_map.hpp"
#include "gl/light_shapes.hpp"
#include "lighting/method.hpp"
#include "lighting/planner.hpp"
#include "gl/program_table.hpp"
#include "gl/render_target.hpp"
#include "model/scene.hpp"
#include "lighting/scene_frame.hpp"
#include "gl/state_cache.hpp"
#include "lighting/texgen.hpp"

namespace lucent::render {

class RendererCore {
 public:
  // `scene` is kept by reference and must outlive the renderer; edits to it
  // between frames (light colours, positions) are seen by the next frame.
  static Result<std::unique_ptr<RendererCore>> create(Display& display, const Scene& scene,
                                                      const RendererDesc& desc = {});
  ~RendererCore();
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

  const DrawCounters& frameCounters() const { return cache_.counters(); }
  // Passes of the last frame that modulate or accumulate drew per pixel
  // instead (spot lights, lights too bright for 8-bit maps, curved pieces).
  std::uint64_t fallbackPasses() const { return fallback_passes_; }
  std::size_t textureBytes() const { return texture_bytes_; }
  // 2D maps plus cookies, radial tables and volumes.
  std::size_t lightMapBytes() const { return (maps_ ? maps_->bytes() : 0) + (shapes_ ? shapes_->bytes() : 0); }
  const LightMapCache* lightMaps() const { return maps_ ? &*maps_ : nullptr; }
  const LightShapeCache* lightShapes() const { return shapes_ ? &*shapes_ : nullptr; }
  // Whether accumulate summed in a half-float light buffer (else 8-bit +
  // headroom); known after the first accumulate frame.
  bool usesLightBuffer() const { return static_cast<bool>(light_fbo_); }
  const RenderTarget& target() const { return target_; }
  // Frame target plus accumulate's half-float light buffer, when made.
  std::size_t targetBytes() const {
    return target_.bytes() + (light_fbo_ ? std::size_t(target_.width()) * target_.height() * 8 : 0);
  }
  const CameraMatrices& camera() const { return camera_; }
  // The plan of the last multi, merged or auto frame (null before one).
  const Plan* lastPlan() const { return last_plan_; }
  // Surfaces merged (drawn into their textures) in the last frame.
  int mergesLastFrame() const { return merges_; }
  // Resident merged textures and whether they are half-float.
  std::size_t mergedBytes() const { return merged_bytes_; }
  bool mergedHalfFloat() const { return merged_half_; }
  // Whether `reference` runs in fragment highp (false: mediump, lower accuracy).
  bool referenceHighp() const { return highp_; }
  int lightsPerReferencePass() const { return lights_per_pass_; }
  StateCache& cache() { return cache_; }
  // What create() changed to fit the device (a texture downscaled past
  // MAX_TEXTURE_SIZE), one line each, for the app to report.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  // A linked variant and the locations its row's uniform groups name.
  struct SurfaceProgram : ProgramUniforms {
    ProgramObject program;
    int light_count = 0;
  };
  // Lights one reference or vertex pass takes at most (and the size of the
  // light uniforms' arrays): GLSL loops unroll, and past this a pass
  // compiles slowly for little gain.
  static constexpr int kMaxLightsPerPass = 32;

  RendererCore(Display& display, const Scene& scene, RenderTarget target);
  Status init(const RendererDesc& desc);
  // init's parts: the vertex buffers and draw order, the materials'
  // textures, the programs every method shares.
  void initGeometry();
  Status initTextures(const RendererDesc& desc);
  Status initPrograms();
  Result<Texture> uploadTexture(const Image& image, Wrap wrap_s, Wrap wrap_t, const std::string& what,
                                glm::vec2& uploaded);
  // The variant `key` (gl/program_table.hpp), linked, its uniforms looked up.
  Result<SurfaceProgram> makeProgram(const ProgramKey& key);
  // Re-syncs the state cache with GL when another renderer used the context.
  void syncState();
  void beginFrame();
  void bindGeometry(GLuint buffer);
  void drawSurfaces(const SurfaceProgram& p);
  // The surface's triangles (from the tessellated buffer when it is bound).
  void drawSurface(int surface);
  // The surface's whole quad (a mesh piece's bounding rectangle): merges.
  void drawQuad(int surface);
  void bindMaterial(const SurfaceProgram& p, int material);
  // The view-projection, relative to the GPU origin (model/camera.hpp), into
  // a program's u_view_proj: every program that draws the scene's geometry.
  void setViewProj(GLint location) const;
  // Programs by variant, compiled on first use and kept (a scene with
  // thousands of lights must not compile a reference pass per 32 of them to
  // render auto).
  Result<const SurfaceProgram*> program(const ProgramKey& key);
  // Uploads p.light_count lights, lights[0..), at `frame`, colours times
  // weights[k] when given.
  void setLightUniforms(const SurfaceProgram& p, const int* lights,
                        const float* weights = nullptr);
  // Every surface with all lights, `per_pass` a pass, ambient on the first.
  Status drawLitPasses(ProgramKind kind, int per_pass);

  // Light-map methods (light_passes.cpp).
  Status initLightMethods(const RendererDesc& desc);
  Status ensureLightMaps();
  // Builds what the maps lack; false (with a warning) when the GL could not.
  bool buildLightMaps();
  bool maps_failed_ = false;   // out of memory even at the smallest size
  std::size_t map_notes_ = 0;  // maps_->notes() already in warnings_
  bool merge_alloc_failed_ = false;  // mergeSurface's last error was an allocation
  std::vector<char> merge_forbidden_;  // per surface: its merged texture could not be made
  std::vector<LightOnSurface> planned_placed_;  // per Plan::lights entry of a multi pass, this frame
  void ensureLightBuffer();
  void placeLights();
  int lightsReaching(int surface) const;  // map lights + 1 for any spot pass
  // Lights a surface takes per pixel this frame: spots, point lights too
  // bright for an 8-bit map, or all on a curved piece.
  const std::vector<int>& pixelLights(int surface) const;
  std::vector<char> curved_lit_;  // per surface: a light reaches a curved piece
  std::vector<std::vector<int>> pixel_lights_;  // per surface, this frame (see placeLights)
  Status renderModulate();
  Status renderAccumulate();
  Status drawAccumulatedLights();
  const LightMapCache::Entry* mapFor(std::size_t surface, const LightOnSurface& placed);
  // U / a for a light on a surface (see latticeFit), remembered per pair
  // while its mix and extent stay the same (static lights, level orbits).
  double fittedExtent(int surface, int light, const LightOnSurface& placed, const LightMapCache::Entry& map);
  struct FitMemo {
    Mix mix;
    double needed_u = -1, a = 1;
  };
  std::unordered_map<std::uint64_t, FitMemo> fits_;
  // mapCanDraw per (surface, light), kept while its inputs stay.
  struct CanDrawMemo {
    double wc = -1, wl = -1, u = -1;
    glm::dvec3 b{-1};
    bool ok = true;
  };
  std::unordered_map<std::uint64_t, CanDrawMemo> can_draw_;
  bool mapCanDrawPair(std::size_t s, std::size_t l, const LightOnSurface& p, const glm::dvec3& albedo);
  // mapCanDraw at the maps' size, without the budget.
  bool mapFits(const LightOnSurface& p, const glm::dvec3& albedo) const;
  void useConstantLight(glm::vec3 value);
  // clip: footprint-clipped (accumulate), else the whole surface (modulate).
  void drawMapLights(int surface, glm::vec3 scale, bool clip);
  Status renderVertex();
  Status drawSpotFallback(int surface, glm::vec3 floor, glm::vec3 scale);
  // Footprint clipping: the window box around the rectangle [lo, hi] of
  // surface s's (a, b), appended to this frame's clip boxes; returns its
  // index, or -1 where the surface is drawn whole (a mesh piece, a corner
  // behind the eye). The pass draws the surface's own triangles inside the
  // box, so it lands on the base pass's depth (GL_EQUAL) and covers only its
  // pixels: a rectangle of other vertices needed a depth offset, which added
  // its light to a neighbour's pixels along shared edges (seed 1000048 of
  // the corpus: one pixel lit twice, 39 levels for 20).
  int appendClipRect(int surface, glm::dvec2 lo, glm::dvec2 hi);
  void drawClipRect(int rect, int surface);

  // multi, merged and auto (planned_passes.cpp).
  Status renderPlanned(Method method);
  // The method's planner, made on first use from the device and descriptor.
  Planner& plannerFor(Method method);
  // Makes what the plan reads (maps, cookies, tables, volumes) and draws
  // its merges; false when an allocation failed and the frame must be
  // planned again without what failed.
  Result<bool> preparePlanned(Method method, const Plan& plan);
  // Every surface's base pass (its merge, or ambient and maybe a folded
  // pass of lights), then the light passes added on top.
  Status drawPlannedBase(const Plan& plan);
  Status drawPlannedLights(const Plan& plan);
  // setLightUniforms for p.light_count planned lights from plan.lights[first].
  void setPlannedLightUniforms(const SurfaceProgram& p, const Plan& plan, int first);
  Status mergeSurface(int surface, const Plan& plan, const PlannedPass& pass);
  // Sets up a multi pass (program, maps, texgen, colours) for surface s,
  // its lights as renderPlanned placed them (planned_placed_).
  Status setupReferencePass(int s, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  Status setupMultiPass(int surface, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // radial and volume passes: any geometry, from light-relative coordinates.
  Status setupRadialPass(int surface, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // The pass's spots' cookies on units first_unit.., their projectors.
  void bindCookies(const SurfaceProgram& p, const Plan& plan, const PlannedPass& pass, int first_unit);
  Status setupPass(int surface, const Plan& plan, const PlannedPass& pass, bool with_ambient);
  // Makes every cookie, table and volume the plan reads; false when one
  // could not be (the plan is then made again without them).
  bool ensureShapes(const Plan& plan);
  std::optional<LightShapeCache> shapes_;
  bool shapes_failed_ = false;
  std::array<float, 16 * kMaxSpotsPerPass> projectors_{};
  std::array<float, 4 * kMaxRadialSlots> light_rel_{};
  std::uint64_t mergeSignature(int surface, const Plan& plan, const PlannedPass& pass) const;
  double estimatePeakIrradiance(int surface) const;

  Display& display_;
  std::uint64_t context_ = 0;
  const Scene& scene_;
  // The scene at the frame being drawn: lights' positions, reach, surface
  // frames; updated first thing in render() (docs/architecture.md).
  SceneFrame now_;
  std::vector<std::string> warnings_;
  RenderTarget target_;
  StateCache cache_;
  CameraMatrices camera_;
  bool highp_ = false;
  int lights_per_pass_ = 1;
  Buffer vertices_;  // every surface's triangles: position, normal, uv, (a, b)
  std::vector<int> surface_first_, surface_count_;  // vertices per surface
  Buffer quads_;     // every surface's quad, 6 vertices each
  // present(): made on its first call.
  ProgramObject present_program_;
  Buffer present_quad_;
  std::vector<int> draw_order_;  // surfaces sorted by material (fewer binds)
  std::vector<Texture> material_textures_;
  std::vector<glm::vec2> material_texture_sizes_;
  Texture white_;
  std::size_t texture_bytes_ = 0;
  SurfaceProgram unlit_;
  SurfaceProgram count_;
  std::map<ProgramKey, SurfaceProgram> programs_;
  std::vector<int> all_lights_;            // 0..n-1
  int vertex_lights_per_pass_ = 1;
  // Light-map methods.
  RendererDesc desc_;
  std::optional<LightMapCache> maps_;
  bool maps_built_ = false;
  std::vector<LightOnSurface> placed_;     // surfaces x lights, this frame
  std::vector<float> headroom_;            // accumulate's k per surface, this frame
  std::vector<int> spot_lights_;
  std::vector<int> map_lights_;            // point lights
  SurfaceProgram lightmap_;
  SurfaceProgram albedo_scaled_;
  SurfaceProgram resolve_;
  Texture light_texture_;
  Framebuffer light_fbo_;
  bool light_buffer_tried_ = false;
  Buffer tessellated_;
  std::vector<int> tess_first_, tess_count_;
  std::uint64_t fallback_passes_ = 0;
  // Footprint-clipped boxes of this frame (see appendClipRect).
  std::vector<ScissorState> clip_rects_;
  std::vector<int> clip_first_;  // per planned pass, or per (surface, light): a box, or -1
  std::vector<int> folded_;        // per surface: the pass drawn as its base, or -1
  // The planner per planned method (multi, merged, auto) and merged textures.
  std::map<Method, std::optional<Planner>> planners_;  // per planned method, made on its first frame
  const Plan* last_plan_ = nullptr;
  struct MergedTexture {
    Texture texture;
    Framebuffer fbo;  // RGBA16F only: rendered in place (see mergeSurface)
    int width = 0, height = 0;
    std::uint64_t signature = 0;
    bool valid = false;
    bool albedo = false;  // holds albedo x E (RGBA8), else E
    bool half = false;    // RGBA16F, else RGBA8 over kMergedHeadroom8
    std::size_t bytes = 0;
    float headroom_8 = RendererDesc::kMergedHeadroom8;  // from the plan's merged_peak
    float headroom() const { return half ? 1.f : headroom_8; }
  };
  std::uint64_t texel_fetches_ = 0;
  std::vector<MergedTexture> merged_;
  // 8-bit merges render here and are copied into their surface's texture.
  struct MergeScratch {
    Texture texture;
    Framebuffer fbo;
    int width = 0, height = 0;
    std::size_t bytes = 0;
  } merge_scratch_;
  Status ensureMergeScratch(int width, int height);
  std::size_t merged_bytes_ = 0;
  bool merged_half_ = false;
  int merges_ = 0;
  std::array<int, kMaxLightsPerPass> planned_lights_{};  // a pass's lights and fade weights
  std::array<float, kMaxLightsPerPass> planned_weights_{};
  std::array<float, 8 * kMaxMultiLights> multi_texgen_{};
  std::array<float, 3 * kMaxMultiLights> multi_colors_{};
  // Per-frame light uniforms, sized once.
  std::vector<float> light_position_, light_color_, light_atten_, light_dir_;
};

}  // namespace lucent::render
