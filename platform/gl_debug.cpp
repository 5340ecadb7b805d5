#include "platform/gl_debug.hpp"

#include <cstdio>

#include "platform/gl.hpp"

namespace lucent {

namespace {

void GL_APIENTRY onDebugMessage(GLenum /*source*/, GLenum type, GLuint id, GLenum severity,
                                GLsizei /*length*/, const GLchar* message, const void* user) {
  if (type != GL_DEBUG_TYPE_ERROR_KHR && severity != GL_DEBUG_SEVERITY_HIGH_KHR) return;
  auto* out = static_cast<std::vector<std::string>*>(const_cast<void*>(user));
  char head[64];
  std::snprintf(head, sizeof head, "KHR_debug id %u: ", id);
  out->push_back(head + std::string(message ? message : ""));
}

}  // namespace

GlErrorTrap::GlErrorTrap(const Display& display) : display_(display) {
  const GlExt& ext = display.ext();
  if (display.caps().khr_debug && ext.debugMessageCallback) {
    glEnable(GL_DEBUG_OUTPUT_KHR);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS_KHR);  // so errors land in the test that made them
    ext.debugMessageCallback(onDebugMessage, &messages_);
    khr_debug_ = true;
  }
}

GlErrorTrap::~GlErrorTrap() {
  if (khr_debug_) {
    display_.ext().debugMessageCallback(nullptr, nullptr);
    glDisable(GL_DEBUG_OUTPUT_KHR);
  }
}

std::vector<std::string> GlErrorTrap::drain() {
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    char text[48];
    std::snprintf(text, sizeof text, "glGetError: 0x%04x", e);
    messages_.push_back(text);
  }
  std::vector<std::string> out;
  out.swap(messages_);
  return out;
}

}  // namespace lucent
