#include "platform/egl_surfaceless.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "platform/gl_context.hpp"

namespace lucent {

namespace {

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

// Whether `name` is a whole word of `list`, honouring LUCENT_DISABLE_EXTENSIONS
// so the "platform missing" path can be tested on a machine that has it.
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

// Mesa hands back one EGLDisplay per platform, and eglTerminate tears down
// every context on it, so terminate only when the last user goes away.
std::mutex gDisplayMutex;
std::map<EGLDisplay, int> gDisplayUsers;

class SurfacelessDisplay final : public Display {
 public:
  SurfacelessDisplay(EGLDisplay dpy, EGLConfig config) : dpy_(dpy), config_(config) {}

  ~SurfacelessDisplay() override {
    if (dpy_ == EGL_NO_DISPLAY) return;
    // This releases whichever context is current on the thread.
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    setCurrentContextToken(0);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(dpy_, surface_);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, context_);
    std::lock_guard<std::mutex> lock(gDisplayMutex);
    if (--gDisplayUsers[dpy_] == 0) {
      gDisplayUsers.erase(dpy_);
      eglTerminate(dpy_);
    }
    eglReleaseThread();
  }

  Status createContext() {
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

  Status recreateContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    setCurrentContextToken(0);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, context_);
    context_ = EGL_NO_CONTEXT;
    if (Status s = createContext(); !s) return s;
    if (Status s = makeCurrent(); !s) return s;
    caps_ = probeCaps();
    ext_ = loadGlExt(caps_);
    reset_ = ContextReset::none;
    return {};
  }

  Status init(const DisplayDesc& desc) {
    if (Status s = createContext(); !s) return s;
    const bool surfacelessCtx =
        hasEglExtension(egl_.display_extensions, "EGL_KHR_surfaceless_context");
    if (desc.force_pbuffer || !surfacelessCtx) {
      Status s = usePbuffer(desc.width > 0 ? desc.width : 1, desc.height > 0 ? desc.height : 1);
      if (!s) return s;
    } else if (Status s = makeCurrent(); !s) {
      return s;
    }
    caps_ = probeCaps();
    ext_ = loadGlExt(caps_);
    return {};
  }

  Backend backend() const override { return Backend::surfaceless; }

  Status makeCurrent() override {
    if (!eglMakeCurrent(dpy_, surface_, surface_, context_)) return eglFailure("eglMakeCurrent");
    setCurrentContextToken(token_);
    return {};
  }

  Status usePbuffer(int width, int height) override {
    const EGLint attribs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    EGLSurface s = eglCreatePbufferSurface(dpy_, config_, attribs);
    if (s == EGL_NO_SURFACE) return eglFailure("eglCreatePbufferSurface");
    EGLSurface old = surface_;
    surface_ = s;
    if (Status st = makeCurrent(); !st) return st;
    if (old != EGL_NO_SURFACE) eglDestroySurface(dpy_, old);
    return {};
  }

  bool hasPbuffer() const override { return surface_ != EGL_NO_SURFACE; }

  EglInfo& info() { return egl_; }

 private:
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLConfig config_ = nullptr;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  std::uint64_t token_ = 0;
};

}  // namespace

Result<std::unique_ptr<Display>> createSurfacelessDisplay(const DisplayDesc& desc) {
  const std::string clientExts = eglString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (clientExts.empty())
    return platformError("EGL: no client extensions; EGL 1.5 or EGL_EXT_client_extensions is required");
  if (!hasEglExtension(clientExts, "EGL_EXT_platform_base"))
    return platformError("EGL: EGL_EXT_platform_base is missing; cannot select a platform");
  if (!hasEglExtension(clientExts, "EGL_MESA_platform_surfaceless"))
    return platformError(
        "EGL: the surfaceless platform (EGL_MESA_platform_surfaceless) is missing; install Mesa's libegl-mesa0");
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getPlatformDisplay) return platformError("EGL: eglGetPlatformDisplayEXT is not available");

  EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) return eglFailure("eglGetPlatformDisplayEXT(surfaceless)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) return eglFailure("eglInitialize(surfaceless)");
  {
    std::lock_guard<std::mutex> lock(gDisplayMutex);
    ++gDisplayUsers[dpy];
  }
  if (!eglBindAPI(EGL_OPENGL_ES_API)) {
    Error e = eglFailure("eglBindAPI(EGL_OPENGL_ES_API)");
    SurfacelessDisplay(dpy, nullptr);  // drops the display reference
    return e;
  }

  // RGBA8 + depth for the pbuffer fallback; FBOs carry their own attachments.
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                  EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                                  EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                  EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 16, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(dpy, configAttribs, &config, 1, &count) || count < 1) {
    SurfacelessDisplay(dpy, nullptr);
    return platformError("EGL: no RGBA8 GLES2 config with depth on the surfaceless platform");
  }

  auto display = std::make_unique<SurfacelessDisplay>(dpy, config);
  EglInfo& info = display->info();
  info.vendor = eglString(dpy, EGL_VENDOR);
  info.version = eglString(dpy, EGL_VERSION);
  info.client_apis = eglString(dpy, EGL_CLIENT_APIS);
  info.client_extensions = clientExts;
  info.display_extensions = eglString(dpy, EGL_EXTENSIONS);
  info.platform = "surfaceless";
  if (Status s = display->init(desc); !s) return s.error();
  return Result<std::unique_ptr<Display>>(std::move(display));
}

}  // namespace lucent
