#pragma once
// What the current GLES2 context offers, split as Filament does into
// extensions and limits. Methods size themselves from `guaranteed` limits
// (GLES 2.0's minimums) unless they check `limits` explicitly.
#include <string>
#include <vector>

namespace lucent {

struct Limits {
  int max_texture_size = 0;
  int max_renderbuffer_size = 0;
  int max_texture_image_units = 0;
  int max_combined_texture_image_units = 0;
  int max_vertex_attribs = 0;
  int max_varying_vectors = 0;
  int max_vertex_uniform_vectors = 0;
  int max_fragment_uniform_vectors = 0;
  int max_viewport_dims[2] = {0, 0};
};

// GLES 2.0 section 6.2 minimums: what a Mali-400 class device may offer.
inline constexpr Limits kGles2Minimums = {
    64, 1, 8, 8, 8, 8, 128, 16, {0, 0}};

// What LUCENT_GLES2_MINIMUMS=1 clamps the probed limits to: GLES 2.0's
// minimums, except sizes. The spec's 64-texel texture and 1-pixel
// renderbuffer no device ships; 2048 is the smallest real GLES2 GPU's
// (PowerVR SGX530; Mali-400 has 4096), so a frame and a light map still fit.
inline constexpr Limits kMinimumDevice = {
    2048, 2048, 8, 8, 8, 8, 128, 16, {2048, 2048}};

struct Caps {
  std::string gl_vendor;
  std::string gl_renderer;
  std::string gl_version;
  std::string glsl_version;
  std::vector<std::string> extensions;  // after LUCENT_DISABLE_EXTENSIONS
  std::vector<std::string> disabled;    // present but disabled by the env switch
  Limits limits;
  bool minimums = false;  // limits clamped to kMinimumDevice (LUCENT_GLES2_MINIMUMS)
  bool fragment_highp = false;  // glGetShaderPrecisionFormat(FRAGMENT, HIGH_FLOAT)
  int fragment_highp_bits = 0;  // its precision in bits, 0 when absent
  int fragment_mediump_bits = 0;
  // Extensions the renderer uses.
  bool khr_debug = false;
  bool oes_depth24 = false;
  bool oes_rgb8_rgba8 = false;
  // Half-float textures that can be rendered to and blended (light buffers).
  bool half_float_target = false;

  bool hasExtension(const std::string& name) const;
};

// Queries the current context. LUCENT_DISABLE_EXTENSIONS (comma or space
// separated names, or "all") hides extensions so fallbacks are testable on a
// capable driver; LUCENT_GLES2_MINIMUMS=1 clamps the limits to
// kMinimumDevice (and LUCENT_DISABLE_FRAGMENT_HIGHP hides fragment highp).
Caps probeCaps();
// LUCENT_DISABLE_EXTENSIONS' items that are no extension name (nor "all"),
// read as probeCaps reads them: a line each (platform/environment.hpp).
std::vector<std::string> disabledExtensionWarnings();

}  // namespace lucent
