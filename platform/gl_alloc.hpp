#pragma once
// GL_OUT_OF_MEMORY, checked where lucent allocates GPU memory, and injected
// where asked so every fallback runs on a driver with memory to spare.
// LUCENT_INJECT_OOM lists kinds, each optionally with how many of its next
// allocations fail ("light_map:1,merged" : the first light map, and every
// merged texture); "all" fails every kind. The renderer's fallbacks:
//   light_map     rebuild the maps at half the size, down to 16; then the
//                 lights they would draw go per pixel
//   merged        that surface is not merged again (multi or per pixel)
//   light_buffer  accumulate sums in the 8-bit framebuffer with headroom
//   texture       the material's texture at half the size, down to 1x1
//   frame         the frame renders into a pbuffer instead of an FBO
// each with a warning (Renderer::warnings()).
#include <string>
#include <vector>

#include "platform/gl.hpp"

namespace lucent {

enum class GlAlloc { light_map, merged, light_buffer, texture, frame };
const char* glAllocName(GlAlloc kind);
// "GL_OUT_OF_MEMORY (0x0505)" and the like, for messages.
std::string glErrorString(GLenum e);

// glGetError() after an allocation of `kind` (drained either way), or
// GL_OUT_OF_MEMORY when LUCENT_INJECT_OOM says this one fails.
GLenum allocationError(GlAlloc kind);
// LUCENT_INJECT_OOM's items that name no kind, or whose count is no whole
// number, read as injection reads them: a line each (platform/environment.hpp).
std::vector<std::string> injectionWarnings();
// Starts the ":count" injections over (tests that set the same value again).
void resetAllocationInjection();

}  // namespace lucent
