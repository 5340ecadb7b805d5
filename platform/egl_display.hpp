#pragma once
// What every EGL backend shares: one EGLDisplay (reference-counted, since
// Mesa hands out one per platform and eglTerminate ends every context on
// it), a GLES2 context (robust where EGL offers it), the surface made
// current with it, and the context token GL names are checked against.
// Backends only find the EGLDisplay, choose a config and make the surface.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdint>
#include <memory>
#include <string>

#include "platform/display.hpp"

namespace lucent {

std::string eglString(EGLDisplay dpy, EGLint name);
std::string eglErrorName(EGLint e);
// "EGL: <what> failed (EGL_BAD_...)" as a platform error (exit 4).
Error eglFailure(const std::string& what);
// Whether `name` is a whole word of `list`, honouring LUCENT_DISABLE_EXTENSIONS
// so a "platform missing" path can be tested on a machine that has it.
bool hasEglExtension(const std::string& list, const std::string& name);

// eglGetPlatformDisplayEXT for `platform` (EGL_PLATFORM_*) and eglInitialize,
// after checking the client extensions name `platform_ext`. `what` names the
// backend in messages.
Result<EGLDisplay> openEglDisplay(EGLenum platform, void* native, const char* platform_ext, const char* what);
// Gives back a reference taken by openEglDisplay (terminates on the last).
void releaseEglDisplay(EGLDisplay dpy);

class EglDisplay : public Display {
 public:
  ~EglDisplay() override;

  Status makeCurrent() override;
  Status recreateContext() override;
  Status usePbuffer(int width, int height) override;
  bool hasPbuffer() const override { return pbuffer_ != EGL_NO_SURFACE; }

  EGLDisplay eglDisplay() const { return dpy_; }
  EGLContext eglContext() const { return context_; }
  EGLSurface eglSurface() const { return surface_; }

 protected:
  // Takes over the reference openEglDisplay gave.
  EglDisplay(EGLDisplay dpy, const char* platform);
  // The first config matching `attribs` whose EGL_NATIVE_VISUAL_ID is
  // `visual` (any when 0).
  Status chooseConfig(const EGLint* attribs, EGLint visual, const char* what);
  Status createContext();
  // Makes `surface` (owned from now on) the current one, with the context.
  Status setSurface(EGLSurface surface);
  // Probes caps and loads extension entry points for the current context.
  void probe();
  // Destroys the surface (before the native window it was made on goes).
  void destroySurface();

  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLConfig config_ = nullptr;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;   // window or pbuffer, or none
  EGLSurface pbuffer_ = EGL_NO_SURFACE;   // surface_ when it is a pbuffer
  std::uint64_t token_ = 0;
  // The native display (X connection, wl_display, gbm device), released
  // after eglTerminate, which may still use it.
  std::shared_ptr<void> native_owner_;
};

// A window backend: the surface is a window's; the frame target falls back
// to its framebuffer 0 (not a pbuffer) when an FBO cannot be made.
class EglWindowDisplay : public EglDisplay {
 public:
  Status usePbuffer(int width, int height) override;
  bool hasPbuffer() const override { return on_window_; }
  bool hasWindow() const override { return true; }
  int windowWidth() const override { return width_; }
  int windowHeight() const override { return height_; }
  std::uint64_t framesPresented() const override { return presented_; }
  bool closeRequested() const override { return close_requested_; }

 protected:
  using EglDisplay::EglDisplay;
  // The window surface of `native`, made current, with the swap interval
  // set. As eglCreatePlatformWindowSurfaceEXT takes it: a Window* on X11, a
  // wl_egl_window* or a gbm_surface* (EGLNativeWindowType differs by which
  // window-system header a file includes, so it is not used here).
  Status makeWindowSurface(void* native, int swap_interval);
  // eglSwapBuffers, with EGL's error as a platform error.
  Status swapEgl();

  int width_ = 0, height_ = 0;
  std::uint64_t presented_ = 0;
  bool close_requested_ = false;
  bool on_window_ = false;
};

}  // namespace lucent
