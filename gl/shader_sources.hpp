#pragma once
// gl/shaders/*.glsl, embedded at build time (cmake/EmbedShaders.cmake).
#include <span>
#include <string_view>

namespace lucent::render {

struct EmbeddedShader {
  const char* name;    // file name, e.g. "reference.frag.glsl"
  const char* source;  // starts with "#version 100"
};

std::span<const EmbeddedShader> embeddedShaders();

// Null when no such file was embedded.
const char* findShaderSource(std::string_view name);

}  // namespace lucent::render
