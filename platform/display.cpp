#include "platform/display.hpp"

#include <utility>

#include "platform/egl_surfaceless.hpp"
#include "platform/gl.hpp"

namespace lucent {

const char* backendName(Backend b) {
  switch (b) {
    case Backend::surfaceless: return "surfaceless";
  }
  return "unknown";
}

const char* contextResetName(ContextReset r) {
  switch (r) {
    case ContextReset::none: return "none";
    case ContextReset::guilty: return "guilty";
    case ContextReset::innocent: return "innocent";
    case ContextReset::unknown: return "unknown";
  }
  return "unknown";
}

ContextReset Display::resetStatus() {
  if (injected_reset_ != ContextReset::none) return std::exchange(injected_reset_, ContextReset::none);
  if (!ext_.getGraphicsResetStatus) return ContextReset::none;
  switch (ext_.getGraphicsResetStatus()) {
    case GL_NO_ERROR: return ContextReset::none;
    case GL_GUILTY_CONTEXT_RESET_KHR: return ContextReset::guilty;
    case GL_INNOCENT_CONTEXT_RESET_KHR: return ContextReset::innocent;
    default: return ContextReset::unknown;
  }
}

Result<std::unique_ptr<Display>> Display::create(const DisplayDesc& desc) {
  switch (desc.backend) {
    case Backend::surfaceless: return createSurfacelessDisplay(desc);
  }
  return platformError("unknown display backend");
}

}  // namespace lucent
