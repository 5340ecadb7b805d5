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

  const Caps& caps() const { return caps_; }
  const GlExt& ext() const { return ext_; }
  const EglInfo& egl() const { return egl_; }

 protected:
  Display() = default;
  Caps caps_;
  GlExt ext_;
  EglInfo egl_;
};

}  // namespace lucent
