#include "platform/display.hpp"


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
  if (reset_ != ContextReset::none || !ext_.getGraphicsResetStatus) return reset_;
  switch (ext_.getGraphicsResetStatus()) {
    case GL_NO_ERROR: break;
    case GL_GUILTY_CONTEXT_RESET_KHR: reset_ = ContextReset::guilty; break;
    case GL_INNOCENT_CONTEXT_RESET_KHR: reset_ = ContextReset::innocent; break;
    default: reset_ = ContextReset::unknown; break;
  }
  return reset_;
}

Result<std::unique_ptr<Display>> Display::create(const DisplayDesc& desc) {
  switch (desc.backend) {
    case Backend::surfaceless: return createSurfacelessDisplay(desc);
  }
  return platformError("unknown display backend");
}

}  // namespace lucent
