#pragma once
// Draws a Scene with one of the methods into a RenderTarget. Everything GPU
// side is built in create() from the CPU scene, so the frame loop neither
// compiles nor allocates.
#include <cstdint>
#include <memory>
#include <vector>

#include "platform/display.hpp"
#include "platform/result.hpp"
#include "render/camera.hpp"
#include "render/gl_object.hpp"
#include "render/method.hpp"
#include "render/render_target.hpp"
#include "render/scene.hpp"
#include "render/state_cache.hpp"

namespace lucent::render {

struct RendererDesc {
  int width = 0;   // 0: 800
  int height = 0;  // 0: 480
};

class Renderer {
 public:
  static Result<std::unique_ptr<Renderer>> create(Display& display, const Scene& scene,
                                                  const RendererDesc& desc = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders frame `frame` (orbiting lights move with it) with `method`.
  Status render(Method method, int frame);
  // The last frame, top row first.
  Image readback();
  // Fragments rasterized by the last frame's draws, counted by replaying them
  // with additive one-level writes. Overwrites the target's contents.
  std::uint64_t countFragments();

  const DrawCounters& frameCounters() const { return cache_.counters(); }
  std::size_t textureBytes() const { return texture_bytes_; }
  const RenderTarget& target() const { return target_; }
  const CameraMatrices& camera() const { return camera_; }
  // Whether `reference` runs in fragment highp (false: mediump, lower accuracy).
  bool referenceHighp() const { return highp_; }
  int lightsPerReferencePass() const { return lights_per_pass_; }
  StateCache& cache() { return cache_; }

 private:
  struct SurfaceProgram {
    ProgramObject program;
    GLint view_proj = -1, ambient = -1, base_color = -1, texture = -1, texture_size = -1;
    GLint light_position = -1, light_color = -1, light_atten = -1, light_dir = -1;
    int light_count = 0;
  };

  Renderer(Display& display, const Scene& scene, RenderTarget target);
  Status init();
  Result<SurfaceProgram> makeProgram(const char* fragment, int light_count);
  void beginFrame();
  void bindGeometry();
  void drawSurfaces(const SurfaceProgram& p);
  void setLightUniforms(const SurfaceProgram& p, int first_light, int frame);

  Display& display_;
  const Scene& scene_;
  RenderTarget target_;
  StateCache cache_;
  CameraMatrices camera_;
  bool highp_ = false;
  int lights_per_pass_ = 1;
  Buffer vertices_;
  std::vector<int> draw_order_;  // surfaces sorted by material (fewer binds)
  std::vector<Texture> material_textures_;
  std::vector<glm::vec2> material_texture_sizes_;
  Texture white_;
  std::size_t texture_bytes_ = 0;
  SurfaceProgram unlit_;
  SurfaceProgram count_;
  std::vector<SurfaceProgram> reference_;  // one per pass of lights
  // Per-frame light uniforms, sized once.
  std::vector<float> light_position_, light_color_, light_atten_, light_dir_;
};

}  // namespace lucent::render
