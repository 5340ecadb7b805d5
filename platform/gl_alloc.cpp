#include "platform/gl_alloc.hpp"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

namespace lucent {

namespace {
// Allocations of each kind seen so far, against the count that fails.
std::mutex gMutex;
std::map<std::string, long> gSeen;

bool injected(const char* kind) {
  const char* env = std::getenv("LUCENT_INJECT_OOM");
  if (!env || !*env) return false;
  std::stringstream list(env);
  for (std::string item; std::getline(list, item, ',');) {
    const size_t colon = item.find(':');
    const std::string name = item.substr(0, colon);
    if (name != kind && name != "all") continue;
    if (colon == std::string::npos) return true;
    const long count = std::strtol(item.c_str() + colon + 1, nullptr, 10);
    std::lock_guard<std::mutex> lock(gMutex);
    // Counted per variable value, so a test setting it anew starts over.
    return gSeen[std::string(env) + "/" + kind]++ < count;
  }
  return false;
}
}  // namespace

std::vector<std::string> injectionWarnings() {
  std::vector<std::string> out;
  const char* env = std::getenv("LUCENT_INJECT_OOM");
  std::stringstream list(env ? env : "");
  constexpr GlAlloc kKinds[] = {GlAlloc::light_map, GlAlloc::merged, GlAlloc::light_buffer, GlAlloc::texture,
                                GlAlloc::frame};
  std::string kinds = "all";
  for (GlAlloc k : kKinds) kinds += std::string(", ") + glAllocName(k);
  for (std::string item; std::getline(list, item, ',');) {
    if (item.empty()) continue;
    const size_t colon = item.find(':');
    const std::string name = item.substr(0, colon);
    bool known = name == "all";
    for (GlAlloc k : kKinds) known = known || name == glAllocName(k);
    const std::string count = colon == std::string::npos ? "" : item.substr(colon + 1);
    if (!known)
      out.push_back("LUCENT_INJECT_OOM: '" + name + "' is not an allocation (" + kinds + "); it fails nothing");
    else if (colon != std::string::npos &&
             (count.empty() || count.size() > 9 || count.find_first_not_of("0123456789") != std::string::npos))
      out.push_back("LUCENT_INJECT_OOM: '" + item + "': the count after ':' is not a whole number");
  }
  return out;
}

void resetAllocationInjection() {
  std::lock_guard<std::mutex> lock(gMutex);
  gSeen.clear();
}

std::string glErrorString(GLenum e) {
  const char* name = e == GL_INVALID_ENUM                    ? "GL_INVALID_ENUM"
                     : e == GL_INVALID_VALUE                 ? "GL_INVALID_VALUE"
                     : e == GL_INVALID_OPERATION             ? "GL_INVALID_OPERATION"
                     : e == GL_OUT_OF_MEMORY                 ? "GL_OUT_OF_MEMORY"
                     : e == GL_INVALID_FRAMEBUFFER_OPERATION ? "GL_INVALID_FRAMEBUFFER_OPERATION"
                                                             : "GL error";
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%04x", unsigned(e));
  return std::string(name) + " (" + hex + ")";
}

const char* glAllocName(GlAlloc kind) {
  switch (kind) {
    case GlAlloc::light_map: return "light_map";
    case GlAlloc::merged: return "merged";
    case GlAlloc::light_buffer: return "light_buffer";
    case GlAlloc::texture: return "texture";
    case GlAlloc::frame: return "frame";
  }
  return "unknown";
}

GLenum allocationError(GlAlloc kind) {
  GLenum e = glGetError();
  // Drained (bounded: a lost context may report GL_CONTEXT_LOST forever).
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  if (injected(glAllocName(kind))) e = GL_OUT_OF_MEMORY;
  return e;
}

}  // namespace lucent
