#include "platform/caps.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "platform/gl.hpp"
#include "platform/environment.hpp"

namespace lucent {

namespace {

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "";
}

int glInt(GLenum name) {
  GLint v = 0;
  glGetIntegerv(name, &v);
  return v;
}

std::vector<std::string> splitNames(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (in >> item) {
    std::stringstream parts(item);
    std::string part;
    while (std::getline(parts, part, ','))
      if (!part.empty()) out.push_back(part);
  }
  return out;
}

}  // namespace

bool Caps::hasExtension(const std::string& name) const {
  return std::find(extensions.begin(), extensions.end(), name) != extensions.end();
}

std::vector<std::string> disabledExtensionWarnings() {
  std::vector<std::string> out;
  const char* env = std::getenv("LUCENT_DISABLE_EXTENSIONS");
  for (const std::string& e : splitNames(env ? env : ""))
    if (e != "all" && e.rfind("GL_", 0) != 0 && e.rfind("EGL_", 0) != 0)
      out.push_back("LUCENT_DISABLE_EXTENSIONS: '" + e + "' is not an extension name (GL_..., EGL_... or all); it disables nothing");
  return out;
}

Caps probeCaps() {
  Caps caps;
  caps.gl_vendor = glString(GL_VENDOR);
  caps.gl_renderer = glString(GL_RENDERER);
  caps.gl_version = glString(GL_VERSION);
  caps.glsl_version = glString(GL_SHADING_LANGUAGE_VERSION);

  std::vector<std::string> off;
  if (const char* env = std::getenv("LUCENT_DISABLE_EXTENSIONS")) off = splitNames(env);
  const bool offAll = std::find(off.begin(), off.end(), "all") != off.end();
  for (const auto& ext : splitNames(glString(GL_EXTENSIONS))) {
    if (offAll || std::find(off.begin(), off.end(), ext) != off.end())
      caps.disabled.push_back(ext);
    else
      caps.extensions.push_back(ext);
  }

  Limits& l = caps.limits;
  l.max_texture_size = glInt(GL_MAX_TEXTURE_SIZE);
  l.max_renderbuffer_size = glInt(GL_MAX_RENDERBUFFER_SIZE);
  l.max_texture_image_units = glInt(GL_MAX_TEXTURE_IMAGE_UNITS);
  l.max_combined_texture_image_units = glInt(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS);
  l.max_vertex_attribs = glInt(GL_MAX_VERTEX_ATTRIBS);
  l.max_varying_vectors = glInt(GL_MAX_VARYING_VECTORS);
  l.max_vertex_uniform_vectors = glInt(GL_MAX_VERTEX_UNIFORM_VECTORS);
  l.max_fragment_uniform_vectors = glInt(GL_MAX_FRAGMENT_UNIFORM_VECTORS);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, l.max_viewport_dims);
  if (switchOn("LUCENT_GLES2_MINIMUMS")) {
    const Limits& m = kMinimumDevice;
    caps.minimums = true;
    l.max_texture_size = std::min(l.max_texture_size, m.max_texture_size);
    l.max_renderbuffer_size = std::min(l.max_renderbuffer_size, m.max_renderbuffer_size);
    l.max_texture_image_units = std::min(l.max_texture_image_units, m.max_texture_image_units);
    l.max_combined_texture_image_units =
        std::min(l.max_combined_texture_image_units, m.max_combined_texture_image_units);
    l.max_vertex_attribs = std::min(l.max_vertex_attribs, m.max_vertex_attribs);
    l.max_varying_vectors = std::min(l.max_varying_vectors, m.max_varying_vectors);
    l.max_vertex_uniform_vectors = std::min(l.max_vertex_uniform_vectors, m.max_vertex_uniform_vectors);
    l.max_fragment_uniform_vectors = std::min(l.max_fragment_uniform_vectors, m.max_fragment_uniform_vectors);
    for (int i = 0; i < 2; ++i) l.max_viewport_dims[i] = std::min(l.max_viewport_dims[i], m.max_viewport_dims[i]);
  }

  // A zero precision means the format is unsupported (GLES 2.0 section 6.1.8).
  GLint range[2] = {0, 0};
  GLint precision = 0;
  glGetShaderPrecisionFormat(GL_FRAGMENT_SHADER, GL_HIGH_FLOAT, range, &precision);
  caps.fragment_highp = precision > 0;
  caps.fragment_highp_bits = precision;
  if (switchOn("LUCENT_DISABLE_FRAGMENT_HIGHP")) {
    caps.fragment_highp = false;
    caps.fragment_highp_bits = 0;
  }
  precision = 0;
  glGetShaderPrecisionFormat(GL_FRAGMENT_SHADER, GL_MEDIUM_FLOAT, range, &precision);
  caps.fragment_mediump_bits = precision;

  caps.khr_debug = caps.hasExtension("GL_KHR_debug");
  caps.oes_depth24 = caps.hasExtension("GL_OES_depth24");
  caps.oes_rgb8_rgba8 = caps.hasExtension("GL_OES_rgb8_rgba8");
  caps.half_float_target = caps.hasExtension("GL_OES_texture_half_float") &&
                           caps.hasExtension("GL_EXT_color_buffer_half_float");
  // Reading the errors of the queries above keeps later checks clean.
  while (glGetError() != GL_NO_ERROR) {
  }
  return caps;
}

}  // namespace lucent
