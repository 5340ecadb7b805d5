#pragma once
// The platform seam: an EGL display with a current GLES2 context. Backends
// (surfaceless today; X11, Wayland and GBM/KMS later) differ only in how they
// get the EGLDisplay and which surface they make current. The platform layer
// renders nothing itself.
#include <memory>
#include <string>

#include "platform/caps.hpp"
#include "platform/gl_ext.hpp"
#include "platform/result.hpp"

namespace lucent {

enum class Backend { surfaceless };

// What glGetGraphicsResetStatus says about the current context.
enum class ContextReset { none, guilty, innocent, unknown };
const char* contextResetName(ContextReset r);

const char* backendName(Backend b);

struct DisplayDesc {
  Backend backend = Backend::surfaceless;
  // Size of the pbuffer fallback; 0 means "only if needed, 1x1".
  int width = 0;
  int height = 0;
  // Always render into a pbuffer instead of relying on surfaceless contexts.
  bool force_pbuffer = false;
};

struct EglInfo {
  std::string vendor;
  std::string version;
  std::string client_apis;
  std::string client_extensions;
  std::string display_extensions;
  std::string platform;
};

class Display {
 public:
  virtual ~Display() = default;
  Display(const Display&) = delete;
  Display& operator=(const Display&) = delete;

  // Creates the display, a config and a GLES2 context, and makes it current.
  // Errors are ErrorKind::platform (exit 4).
  static Result<std::unique_ptr<Display>> create(const DisplayDesc& desc = {});

  virtual Backend backend() const = 0;
  virtual Status makeCurrent() = 0;
  // Makes a w x h pbuffer current, the fallback target when an FBO of that
  // size cannot be completed. Its default framebuffer is then drawable.
  virtual Status usePbuffer(int width, int height) = 0;
  // True while a pbuffer (not an FBO-less surfaceless context) is current.
  virtual bool hasPbuffer() const = 0;
  // Destroys the GLES2 context and creates and makes current a new one (the
  // surface stays), as an app does after a reset; capabilities are probed
  // again. Every GL object of the old context is gone: renderers built on it
  // report contextLost() and must rebuild().
  virtual Status recreateContext() = 0;

  // Whether the context was reset (GL_KHR_robustness or GL_EXT_robustness,
  // on a context created with EGL_EXT_create_context_robustness's
  // lose-context-on-reset strategy where EGL offers it); none when neither
  // extension exists. resetDetection() says whether it can ever report one.
  ContextReset resetStatus();
  bool resetDetection() const { return ext_.getGraphicsResetStatus != nullptr; }
  // Once a reset is seen it is reported until recreateContext(), to every
  // renderer on this display.
  // Makes resetStatus() report `r`, as a driver would after a GPU reset:
  // for testing an app's recovery on drivers that never reset.
  void injectResetForTesting(ContextReset r) { reset_ = r; }

  const Caps& caps() const { return caps_; }
  const GlExt& ext() const { return ext_; }
  const EglInfo& egl() const { return egl_; }

 protected:
  Display() = default;
  Caps caps_;
  GlExt ext_;
  EglInfo egl_;
  ContextReset reset_ = ContextReset::none;  // seen (or injected), until a new context
};

}  // namespace lucent
