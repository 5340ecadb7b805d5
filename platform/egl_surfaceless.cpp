#include "platform/egl_surfaceless.hpp"

#include "platform/egl_display.hpp"

namespace lucent {

namespace {

class SurfacelessDisplay final : public EglDisplay {
 public:
  explicit SurfacelessDisplay(EGLDisplay dpy) : EglDisplay(dpy, "surfaceless") {}

  Status init(const DisplayDesc& desc) {
    // RGBA8 + depth for the pbuffer fallback; FBOs carry their own attachments.
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                    EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                                    EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                    EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 16, EGL_NONE};
    if (Status s = chooseConfig(configAttribs, 0, "surfaceless"); !s) return s;
    if (Status s = createContext(); !s) return s;
    const bool surfacelessCtx = hasEglExtension(egl_.display_extensions, "EGL_KHR_surfaceless_context");
    if (desc.force_pbuffer || !surfacelessCtx) {
      Status s = usePbuffer(desc.width > 0 ? desc.width : 1, desc.height > 0 ? desc.height : 1);
      if (!s) return s;
    } else if (Status s = makeCurrent(); !s) {
      return s;
    }
    probe();
    return {};
  }

  Backend backend() const override { return Backend::surfaceless; }
};

}  // namespace

Result<std::unique_ptr<Display>> createSurfacelessDisplay(const DisplayDesc& desc) {
  auto dpy = openEglDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "EGL_MESA_platform_surfaceless",
                            "surfaceless");
  if (!dpy) return dpy.error();
  auto display = std::make_unique<SurfacelessDisplay>(*dpy);
  if (Status s = display->init(desc); !s) return s.error();
  return Result<std::unique_ptr<Display>>(std::move(display));
}

}  // namespace lucent
