#pragma once
// What every method draws through (docs/architecture.md, "Methods"): the
// scene and its per-frame data, the target, the state cache, the camera,
// the scene's geometry and textures, the program variants, and the light
// maps and shapes that several methods share. One per renderer; the method
// units (render/methods/) keep a reference and own only their own state.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "render/methods/light_resources.hpp"
#include "render/methods/renderer_desc.hpp"

#include "platform/display.hpp"
#include "platform/result.hpp"
#include "model/camera.hpp"
#include "model/scene.hpp"
#include "gl/gl_object.hpp"
#include "gl/program_table.hpp"
#include "gl/render_target.hpp"
#include "gl/state_cache.hpp"
#include "lighting/scene_frame.hpp"

namespace lucent::render {

// A linked variant and the locations its row's uniform groups name.
struct SurfaceProgram : ProgramUniforms {
  ProgramObject program;
  int light_count = 0;
};

// A vertex buffer of every surface's triangles and each surface's range.
struct SurfaceBuffer {
  Buffer buffer;
  std::vector<int> first, count;
};

// A static vertex buffer of `data` (kFloatsPerVertex floats a vertex).
Buffer uploadVertices(StateCache& cache, const std::vector<float>& data, const char* name);  // name: its debug label

// Counts of the frame being drawn, zeroed when it begins.
struct FrameStats {
  // Passes modulate or accumulate drew per pixel instead of from maps.
  std::uint64_t fallback_passes = 0;
  int merges = 0;  // surfaces drawn into their merged textures
};

class FrameContext;

// A half-float light buffer of the target's size (EXT_color_buffer_half_float)
// that shares the target's depth, so its passes test GL_EQUAL: many additive
// passes summed without an 8-bit rounding each (accumulate; the reference
// past one pass: docs/accuracy.md, "The reference's passes").
struct LightBuffer {
  Texture texture;
  Framebuffer fbo;
  std::size_t bytes = 0;
  explicit operator bool() const { return static_cast<bool>(fbo); }
};
// FrameContext holds two: the sum (accumulate's, the reference's) and a
// group of the reference's passes.
enum class LightBufferUse { sum, group };
// The `resolve` program bound to read `from` (unit 1) under GL_EQUAL,
// added or replacing: its draws write albedo (unit 0, the bound material's)
// x the light buffer's texel at each pixel, clamped to [0, 1]. Accumulate's
// multiply, the reference's copy and a batch's adding pass.
Result<const SurfaceProgram*> useResolve(FrameContext& ctx, const LightBuffer& from, bool add);
// Draws a light buffer holding albedo x E over every surface's pixels into
// the bound framebuffer (depth GL_EQUAL), added or replacing, clamped to
// [0, 1]: `resolve` with a white albedo.
Status copyLightBuffer(FrameContext& ctx, const LightBuffer& from, bool add);

class FrameContext {
 public:
  // Lights one reference or vertex pass takes at most (and the size of the
  // light uniforms' arrays): GLSL loops unroll, and past this a pass
  // compiles slowly for little gain.
  static constexpr int kMaxLightsPerPass = 32;

  FrameContext(Display& display, const Scene& scene, RenderTarget target, const RendererDesc& desc);
  ~FrameContext();
  FrameContext(const FrameContext&) = delete;
  FrameContext& operator=(const FrameContext&) = delete;
  // The geometry, the materials' textures, the shared programs, the light
  // maps' and shapes' caches.
  Status init();

  // Re-syncs the state cache with GL when another renderer used the context.
  void syncState();
  // Clears the target and starts recording the frame's draws (its counters
  // and stats from zero).
  void beginFrame();

  // The variant `key` (gl/program_table.hpp), compiled on first use and
  // kept (a scene with thousands of lights must not compile a reference
  // pass per 32 of them to render auto).
  Result<const SurfaceProgram*> program(const ProgramKey& key);

  void bindGeometry(GLuint buffer);
  GLuint geometry() const { return geometry_; }  // what bindGeometry last pointed the attributes into
  // The buffer drawSurface draws from: the scene's triangles unless a
  // method (vertex) draws its own tessellation; null: the triangles.
  void useSurfaces(const SurfaceBuffer* surfaces) { surfaces_in_use_ = surfaces ? surfaces : &triangles_; }
  // The surface's triangles.
  void drawSurface(int surface);
  // The surface's whole quad (a mesh piece's bounding rectangle): merges.
  void drawQuad(int surface);
  // Every surface in draw order with `p`, its materials bound.
  void drawSurfaces(const SurfaceProgram& p);
  void bindMaterial(const SurfaceProgram& p, int material);
  // The view-projection, relative to the GPU origin (model/camera.hpp), into
  // a program's u_view_proj: every program that draws the scene's geometry.
  void setViewProj(GLint location) const;
  // Uploads p.light_count lights, lights[0..), at this frame, colours times
  // weights[k] when given.
  // windows: PlannedLight::window per light (programs built with WINDOW), or none.
  void setLightUniforms(const SurfaceProgram& p, const int* lights, const float* weights = nullptr,
                        const float* windows = nullptr);

  // Footprint clipping: the window box around the rectangle [lo, hi] of
  // surface s's (a, b), appended to this frame's clip boxes; returns its
  // index, or -1 where the surface is drawn whole (a mesh piece, a corner
  // behind the eye). The pass draws the surface's own triangles inside the
  // box, so it lands on the base pass's depth (GL_EQUAL) and covers only its
  // pixels: a rectangle of other vertices needed a depth offset, which added
  // its light to a neighbour's pixels along shared edges (seed 1000048 of
  // the corpus: one pixel lit twice, 39 levels for 20).
  // Within `tile` (window pixels) where the pass belongs to a tile: a mesh
  // piece's or a crossing rectangle's pass then draws the whole tile.
  int appendClipRect(int surface, glm::dvec2 lo, glm::dvec2 hi, const PixelBox* tile = nullptr);
  void clearClipRects() { clip_rects_.clear(); }
  const ScissorState& clipRect(int rect) const { return clip_rects_[size_t(rect)]; }
  void drawClipRect(int rect, int surface);

  const std::vector<int>& drawOrder() const { return draw_order_; }  // surfaces sorted by material
  const std::vector<int>& allLights() const { return all_lights_; }   // 0..n-1
  GLuint whiteTexture() const { return white_.id(); }
  GLuint triangles() const { return triangles_.buffer.id(); }
  GLuint quads() const { return quads_.id(); }
  // `texture` over the whole bound framebuffer, texel for texel
  // (present.vert and .frag), with the blend and depth state as set: the
  // frame onto a window, or a group of passes' sum onto the reference's
  // light buffer, where drawing the surfaces would add a pixel twice where
  // two of them tie in depth. `pass`: counted as a pass of the frame (never
  // recorded: the fragment count replays surfaces).
  Status drawScreenTexture(GLuint texture, bool pass);
  // The light buffer for `use`, made on the first ask and kept; null where
  // desc.light_buffer is off, the device has no half-float target or the
  // frame is a pbuffer, and where making it failed (the first asker's
  // warning then: "WHO: no half-float light buffer (why); FALLBACK").
  const LightBuffer* lightBuffer(LightBufferUse use, const char* who, const char* fallback);
  bool usesLightBuffer() const { return light_buffers_[0] || light_buffers_[1]; }
  // Whether lightBuffer may make one here (it may still run out of memory).
  bool mayUseLightBuffer() const;
  std::size_t lightBufferBytes() const { return light_buffers_[0].bytes + light_buffers_[1].bytes; }
  const SurfaceProgram& unlitProgram() const { return unlit_; }
  const SurfaceProgram& countProgram() const { return count_; }
  std::size_t textureBytes() const { return texture_bytes_; }
  // The scene's vertex buffers (its triangles and quads) and the screen quad.
  std::size_t geometryBytes() const { return geometry_bytes_; }

  Display& display;
  const Scene& scene;
  const RendererDesc desc;
  // The scene at the frame being drawn: lights' positions, reach, surface
  // frames; updated first thing each frame (docs/architecture.md).
  SceneFrame now;
  RenderTarget target;
  StateCache cache;
  CameraMatrices camera;
  bool highp = false;       // fragment highp: reference at full accuracy
  int lights_per_pass = 1;  // lights one reference pass takes on this device
  // What create() changed to fit the device, one line each.
  std::vector<std::string> warnings;
  FrameStats stats;
  LightResources lights;

 private:
  LightBuffer light_buffers_[2];  // by LightBufferUse
  bool light_buffer_tried_[2] = {false, false};
  ProgramObject screen_program_;  // drawScreenTexture's, made on first use
  Buffer screen_quad_;
  Result<SurfaceProgram> makeProgram(const ProgramKey& key);
  void initGeometry();
  Status initTextures();
  Status initPrograms();
  Result<Texture> uploadTexture(const Image& image, Wrap wrap_s, Wrap wrap_t, const std::string& what,
                                glm::vec2& uploaded);

  SurfaceBuffer triangles_;  // every surface's triangles: position, normal, uv, (a, b)
  const SurfaceBuffer* surfaces_in_use_ = &triangles_;
  Buffer quads_;             // every surface's quad, 6 vertices each
  std::vector<int> draw_order_;
  std::vector<Texture> material_textures_;
  std::vector<glm::vec2> material_texture_sizes_;
  Texture white_;
  std::size_t texture_bytes_ = 0;
  std::size_t geometry_bytes_ = 0;
  // The buffer the vertex attributes last pointed into (bindGeometry): not
  // the cache's array buffer, which an upload binds without them (vertex's
  // tessellation on its first frame drew from the scene's buffer).
  GLuint geometry_ = 0;
  SurfaceProgram unlit_;
  SurfaceProgram count_;
  std::map<ProgramKey, SurfaceProgram> programs_;
  std::vector<int> all_lights_;
  std::vector<ScissorState> clip_rects_;  // this frame's (see appendClipRect)
  // Per-frame light uniforms, sized once.
  std::vector<float> light_position_, light_color_, light_atten_, light_dir_;
};

}  // namespace lucent::render
