#include "platform/egl_display.hpp"

#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "platform/gl_context.hpp"
#include "platform/gl_label.hpp"

namespace lucent {

std::string eglString(EGLDisplay dpy, EGLint name) {
  const char* s = eglQueryString(dpy, name);
  return s ? s : "";
}

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: {
      std::ostringstream o;
      o << "EGL error 0x" << std::hex << e;
      return o.str();
    }
  }
}

Error eglFailure(const std::string& what) {
  return platformError("EGL: " + what + " failed (" + eglErrorName(eglGetError()) + ")");
}

bool hasEglExtension(const std::string& list, const std::string& name) {
  if (const char* off = std::getenv("LUCENT_DISABLE_EXTENSIONS")) {
    std::string o = std::string(" ") + off + " ";
    for (char& c : o)
      if (c == ',') c = ' ';
    if (o.find(" " + name + " ") != std::string::npos || o.find(" all ") != std::string::npos)
      return false;
  }
  return (" " + list + " ").find(" " + name + " ") != std::string::npos;
}

namespace {
std::mutex gDisplayMutex;
std::map<EGLDisplay, int> gDisplayUsers;
}  // namespace

Result<EGLDisplay> openEglDisplay(EGLenum platform, void* native, const char* platform_ext, const char* what) {
  const std::string clientExts = eglString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (clientExts.empty())
    return platformError("EGL: no client extensions; EGL 1.5 or EGL_EXT_client_extensions is required");
  if (!hasEglExtension(clientExts, "EGL_EXT_platform_base"))
    return platformError("EGL: EGL_EXT_platform_base is missing; cannot select a platform");
  if (!hasEglExtension(clientExts, platform_ext))
    return platformError(std::string("EGL: the ") + what + " platform (" + platform_ext +
                         ") is missing; install Mesa's libegl-mesa0");
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getPlatformDisplay) return platformError("EGL: eglGetPlatformDisplayEXT is not available");
  EGLDisplay dpy = getPlatformDisplay(platform, native, nullptr);
  if (dpy == EGL_NO_DISPLAY) return eglFailure(std::string("eglGetPlatformDisplayEXT(") + what + ")");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) return eglFailure(std::string("eglInitialize(") + what + ")");
  std::lock_guard<std::mutex> lock(gDisplayMutex);
  ++gDisplayUsers[dpy];
  return dpy;
}

void releaseEglDisplay(EGLDisplay dpy) {
  std::lock_guard<std::mutex> lock(gDisplayMutex);
  if (--gDisplayUsers[dpy] == 0) {
    gDisplayUsers.erase(dpy);
    eglTerminate(dpy);
  }
}

EglDisplay::EglDisplay(EGLDisplay dpy, const char* platform) : dpy_(dpy) {
  egl_.vendor = eglString(dpy, EGL_VENDOR);
  egl_.version = eglString(dpy, EGL_VERSION);
  egl_.client_apis = eglString(dpy, EGL_CLIENT_APIS);
  egl_.client_extensions = eglString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  egl_.display_extensions = eglString(dpy, EGL_EXTENSIONS);
  egl_.platform = platform;
}

EglDisplay::~EglDisplay() {
  if (dpy_ == EGL_NO_DISPLAY) return;
  // This releases whichever context is current on the thread.
  eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  setCurrentContextToken(0);
  destroySurface();
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, context_);
  releaseEglDisplay(dpy_);
  eglReleaseThread();
}

void EglDisplay::destroySurface() {
  if (surface_ == EGL_NO_SURFACE) return;
  if (eglGetCurrentSurface(EGL_DRAW) == surface_) {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    setCurrentContextToken(0);
  }
  eglDestroySurface(dpy_, surface_);
  surface_ = pbuffer_ = EGL_NO_SURFACE;
}

Status EglDisplay::chooseConfig(const EGLint* attribs, EGLint visual, const char* what) {
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return eglFailure("eglBindAPI(EGL_OPENGL_ES_API)");
  EGLint count = 0;
  if (!eglChooseConfig(dpy_, attribs, nullptr, 0, &count) || count < 1)
    return platformError(std::string("EGL: no RGBA8 GLES2 config with depth on the ") + what + " platform");
  std::vector<EGLConfig> configs(static_cast<size_t>(count));
  eglChooseConfig(dpy_, attribs, configs.data(), count, &count);
  for (EGLint i = 0; i < count; ++i) {
    EGLint id = 0;
    eglGetConfigAttrib(dpy_, configs[static_cast<size_t>(i)], EGL_NATIVE_VISUAL_ID, &id);
    if (visual == 0 || id == visual) {
      config_ = configs[static_cast<size_t>(i)];
      return {};
    }
  }
  return platformError(std::string("EGL: no GLES2 config on the ") + what + " platform matches its native format");
}

Status EglDisplay::createContext() {
  // Lose the context on a GPU reset (and say so) where EGL can ask for it;
  // the default strategy never reports one.
  const bool robust = hasEglExtension(egl_.display_extensions, "EGL_EXT_create_context_robustness");
  const EGLint robustAttribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY_EXT,
                                  EGL_LOSE_CONTEXT_ON_RESET_EXT, EGL_NONE};
  const EGLint plainAttribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  context_ = robust ? eglCreateContext(dpy_, config_, EGL_NO_CONTEXT, robustAttribs) : EGL_NO_CONTEXT;
  if (context_ == EGL_NO_CONTEXT) context_ = eglCreateContext(dpy_, config_, EGL_NO_CONTEXT, plainAttribs);
  if (context_ == EGL_NO_CONTEXT) return eglFailure("eglCreateContext(GLES 2)");
  token_ = newContextToken();
  return {};
}

void EglDisplay::probe() {
  caps_ = probeCaps();
  ext_ = loadGlExt(caps_);
  setGlLabels(ext_);  // this context's debug names, or none
}

Status EglDisplay::recreateContext() {
  eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  setCurrentContextToken(0);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, context_);
  context_ = EGL_NO_CONTEXT;
  if (Status s = createContext(); !s) return s;
  if (Status s = makeCurrent(); !s) return s;
  probe();
  reset_ = ContextReset::none;
  return {};
}

Status EglDisplay::makeCurrent() {
  if (!eglMakeCurrent(dpy_, surface_, surface_, context_)) return eglFailure("eglMakeCurrent");
  setCurrentContextToken(token_);
  return {};
}

Status EglDisplay::setSurface(EGLSurface surface) {
  EGLSurface old = surface_;
  surface_ = surface;
  if (Status st = makeCurrent(); !st) {
    surface_ = old;
    eglDestroySurface(dpy_, surface);
    return st;
  }
  if (old != EGL_NO_SURFACE) eglDestroySurface(dpy_, old);
  return {};
}

Status EglDisplay::usePbuffer(int width, int height) {
  const EGLint attribs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
  EGLSurface s = eglCreatePbufferSurface(dpy_, config_, attribs);
  if (s == EGL_NO_SURFACE) return eglFailure("eglCreatePbufferSurface");
  if (Status st = setSurface(s); !st) return st;
  pbuffer_ = s;
  return {};
}

namespace {

// The app's context: lucent borrows it and gives nothing back to EGL.
class ExternalDisplay final : public Display {
 public:
  ExternalDisplay() { adopt(); }
  Backend backend() const override { return Backend::external; }
  Status makeCurrent() override {
    if (eglGetCurrentContext() != context_ && !eglMakeCurrent(dpy_, draw_, read_, context_))
      return eglFailure("eglMakeCurrent (the app's context)");
    setCurrentContextToken(token_);
    return {};
  }
  Status usePbuffer(int, int) override {
    return platformError("the frame target could not be made, and lucent makes no surface in the app's context");
  }
  bool hasPbuffer() const override { return false; }
  // The app made a new context current (after a reset): lucent adopts it.
  Status recreateContext() override {
    if (eglGetCurrentContext() == EGL_NO_CONTEXT) return platformError("no EGL context is current on this thread");
    adopt();
    reset_ = ContextReset::none;
    return {};
  }

 private:
  void adopt() {
    dpy_ = eglGetCurrentDisplay();
    context_ = eglGetCurrentContext();
    draw_ = eglGetCurrentSurface(EGL_DRAW);
    read_ = eglGetCurrentSurface(EGL_READ);
    token_ = newContextToken();
    setCurrentContextToken(token_);
    egl_.vendor = eglString(dpy_, EGL_VENDOR);
    egl_.version = eglString(dpy_, EGL_VERSION);
    egl_.client_apis = eglString(dpy_, EGL_CLIENT_APIS);
    egl_.client_extensions = eglString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    egl_.display_extensions = eglString(dpy_, EGL_EXTENSIONS);
    egl_.platform = "external";
    caps_ = probeCaps();
    ext_ = loadGlExt(caps_);
    setGlLabels(ext_);
  }
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface draw_ = EGL_NO_SURFACE, read_ = EGL_NO_SURFACE;
  std::uint64_t token_ = 0;
};

}  // namespace

Result<std::unique_ptr<Display>> Display::wrapCurrent() {
  if (eglGetCurrentContext() == EGL_NO_CONTEXT)
    return platformError("no EGL context is current on this thread (make the app's GLES2 context current first)");
  EGLint client = 0;
  eglQueryContext(eglGetCurrentDisplay(), eglGetCurrentContext(), EGL_CONTEXT_CLIENT_VERSION, &client);
  if (eglQueryAPI() != EGL_OPENGL_ES_API || client < 2)
    return platformError("the current EGL context is not OpenGL ES 2 or later");
  return Result<std::unique_ptr<Display>>(std::unique_ptr<Display>(new ExternalDisplay()));
}

Status EglWindowDisplay::usePbuffer(int width, int height) {
  if (width != width_ || height != height_)
    return platformError("the " + std::to_string(width) + "x" + std::to_string(height) +
                         " frame target could not be made, and the window (" + std::to_string(width_) + "x" +
                         std::to_string(height_) + ") cannot stand in for it");
  on_window_ = true;
  return makeCurrent();
}

Status EglWindowDisplay::makeWindowSurface(void* native, int swap_interval) {
  auto create = reinterpret_cast<PFNEGLCREATEPLATFORMWINDOWSURFACEEXTPROC>(
      eglGetProcAddress("eglCreatePlatformWindowSurfaceEXT"));
  if (!create) return platformError("EGL: eglCreatePlatformWindowSurfaceEXT is not available");
  EGLSurface s = create(dpy_, config_, native, nullptr);
  if (s == EGL_NO_SURFACE) return eglFailure("eglCreatePlatformWindowSurfaceEXT");
  if (Status st = setSurface(s); !st) return st;
  // Not every driver honours it (Xvfb has no vertical blank); pacing then
  // falls to the caller.
  eglSwapInterval(dpy_, swap_interval);
  return {};
}

Status EglWindowDisplay::swapEgl() {
  if (!eglSwapBuffers(dpy_, surface_)) return eglFailure("eglSwapBuffers");
  return {};
}

}  // namespace lucent
