#pragma once
// What a renderer is made with (render/renderer.hpp): the frame's size and
// each method's settings. The methods' layer holds it, since every field is
// read by the frame context or a method's unit; zero is the default of each.
#include <cstddef>

#include "gl/light_map.hpp"
#include "model/cost_profile.hpp"
#include "gl/light_shapes.hpp"
#include "lighting/planner.hpp"

namespace lucent::render {

struct RendererDesc {
  int width = 0;   // 0: 800
  int height = 0;  // 0: 480
  LightMapDesc maps;  // light maps: modulate's, accumulate's and the planned methods' map passes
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
  // auto may batch a dense surface's map lights into that light buffer
  // (docs/planner.md, "Batches"); false: tiles, as without a light buffer.
  bool batches = true;
  // auto may draw a surface (or tile) that its lights saturate white, its
  // base pass alone (docs/planner.md, "White surfaces"); false: it draws the
  // few lights that saturate it.
  bool white = true;
  // auto may split a pass whose lights lie apart (docs/planner.md, "Split
  // passes"); false: K lights a pass, as multi.
  bool split = true;
  // multi, merged and auto (the planner): light passes per surface (0:
  // kDefaultBudget), lights per multi pass (0: kMaxMultiLights), merged
  // textures' memory (0: kDefaultMergeBudgetBytes), footprint clipping.
  int budget = 0;
  int lights_per_pass = 0;
  std::size_t merge_budget_bytes = 0;
  bool clip = true;
  double error_target = 0;  // auto: see PlanDesc
  // What auto prices plans with (docs/planner.md, "Costs"): llvmpipe's
  // built in, or one `lucent calibrate` measured (assets/profile_file.hpp).
  CostProfile costs;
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
  static constexpr float kMergedHeadroom8 = float(render::kMergedHeadroom8);  // lighting/planner.hpp
  static constexpr int kDefaultTessellation = 8;
};

}  // namespace lucent::render
