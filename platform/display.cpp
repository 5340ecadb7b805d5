#include "platform/display.hpp"


#include "platform/egl_display.hpp"
#include "platform/egl_surfaceless.hpp"
#include "platform/gl.hpp"
#ifdef LUCENT_HAVE_X11
#include "platform/x11_display.hpp"
#endif
#ifdef LUCENT_HAVE_WAYLAND
#include "platform/wayland_display.hpp"
#endif
#ifdef LUCENT_HAVE_KMS
#include "platform/kms_display.hpp"
#endif

namespace lucent {

const char* backendName(Backend b) {
  switch (b) {
    case Backend::surfaceless: return "surfaceless";
    case Backend::x11: return "x11";
    case Backend::wayland: return "wayland";
    case Backend::kms: return "kms";
    case Backend::external: return "external";
  }
  return "unknown";
}

bool parseBackend(const std::string& name, Backend* out) {
  for (Backend b : {Backend::surfaceless, Backend::x11, Backend::wayland, Backend::kms})
    if (name == backendName(b)) {
      *out = b;
      return true;
    }
  return false;
}

bool backendBuilt(Backend b) {
  switch (b) {
    case Backend::surfaceless: return true;
#ifdef LUCENT_HAVE_X11
    case Backend::x11: return true;
#endif
#ifdef LUCENT_HAVE_WAYLAND
    case Backend::wayland: return true;
#endif
#ifdef LUCENT_HAVE_KMS
    case Backend::kms: return true;
#endif
    default: return false;
  }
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
#ifdef LUCENT_HAVE_X11
    case Backend::x11: return createX11Display(desc);
#endif
#ifdef LUCENT_HAVE_WAYLAND
    case Backend::wayland: return createWaylandDisplay(desc);
#endif
#ifdef LUCENT_HAVE_KMS
    case Backend::kms: return createKmsDisplay(desc);
#endif
    case Backend::external: return wrapCurrent();
    default: break;
  }
  return platformError(std::string("the ") + backendName(desc.backend) +
                       " backend is not in this build (its development libraries were missing when it was configured)");
}

}  // namespace lucent
