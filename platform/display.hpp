#pragma once
// The platform seam: an EGL display with a current GLES2 context. Backends
// (surfaceless, X11, Wayland, GBM/KMS) differ only in how they get the
// EGLDisplay and which surface they make current; the window backends also
// show framebuffer 0 with swapBuffers(). The platform layer renders nothing
// itself.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "platform/caps.hpp"
#include "platform/frame_size.hpp"
#include "platform/gl_ext.hpp"
#include "platform/result.hpp"

namespace lucent {

// external: the app's own EGL context, current on the creating thread;
// lucent makes no display, context or surface and destroys none.
enum class Backend { surfaceless, x11, wayland, kms, external };

// What glGetGraphicsResetStatus says about the current context.
enum class ContextReset { none, guilty, innocent, unknown };
const char* contextResetName(ContextReset r);

const char* backendName(Backend b);
// "surfaceless", "x11", "wayland" or "kms"; false for anything else.
bool parseBackend(const std::string& name, Backend* out);
// Whether this build has the backend (X11, Wayland and KMS need their
// libraries at build time).
bool backendBuilt(Backend b);

struct DisplayDesc {
  Backend backend = Backend::surfaceless;
  // surfaceless: size of the pbuffer fallback; 0 means "only if needed, 1x1".
  // x11, wayland: the window's size (0: kDefaultWidth x kDefaultHeight), unless fullscreen.
  // kms: ignored (the mode sets it).
  int width = 0;
  int height = 0;
  // Always render into a pbuffer instead of relying on surfaceless contexts.
  bool force_pbuffer = false;
  // x11, wayland: ask for a fullscreen window (its size is the output's).
  bool fullscreen = false;
  const char* title = nullptr;  // window title; null: "lucent"
  // kms: the DRM device ("/dev/dri/card0"); empty: the first card with a
  // connected connector. The connector by name ("HDMI-A-1", "Virtual-1") or
  // index among the card's connectors ("0"); empty: the first connected.
  // The mode as "WxH" or "WxH@Hz"; empty: the connector's preferred mode.
  std::string device;
  std::string connector;
  std::string mode;
  // Window backends: 1 waits for vertical blank in swapBuffers() (vsync);
  // 0 does not where the backend allows.
  int swap_interval = 1;
};

struct EglInfo {
  std::string vendor;
  std::string version;
  std::string client_apis;
  std::string client_extensions;
  std::string display_extensions;
  std::string platform;
};

// Pointer and keys in a window (`lucent view`), in window pixels from the
// top left. Only windows report them.
struct InputEvent {
  enum class Kind { press, release, motion, scroll, key };
  Kind kind = Kind::motion;
  int x = 0, y = 0;  // the pointer
  int button = 0;    // press, release: 1 left, 2 middle, 3 right
  int scroll = 0;    // scroll: +1 a notch up (away from the user), -1 down
  char key = 0;      // key: its character ('a', 'M', '1', '+'), or kEscapeKey
};
inline constexpr char kEscapeKey = 27;

// The input a window gathers until the app takes it. Only `lucent view`
// takes it; a kiosk never does, so it keeps the newest kMax events and
// drops the oldest (a pointer moved over a kiosk for days must not grow
// its memory).
class InputQueue {
 public:
  static constexpr std::size_t kMax = 1024;
  void push(const InputEvent& e) {
    if (events_.size() == kMax) events_.erase(events_.begin(), events_.begin() + kMax / 2);
    events_.push_back(e);
  }
  // Oldest first, and the queue emptied.
  std::vector<InputEvent> take() { return std::exchange(events_, {}); }
  std::size_t size() const { return events_.size(); }

 private:
  std::vector<InputEvent> events_;
};

class Display {
 public:
  virtual ~Display() = default;
  Display(const Display&) = delete;
  Display& operator=(const Display&) = delete;

  // Creates the display, a config and a GLES2 context, and makes it current.
  // Errors are ErrorKind::platform (exit 4).
  static Result<std::unique_ptr<Display>> create(const DisplayDesc& desc = {});
  // Backend::external: wraps the EGL context current on this thread (the
  // app's); makeCurrent() makes it current again with the surfaces it had.
  static Result<std::unique_ptr<Display>> wrapCurrent();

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

  // Window backends (x11, wayland, kms) show framebuffer 0 of their surface.
  virtual bool hasWindow() const { return false; }
  // The window's size in pixels (the mode's on kms); 0 x 0 without one.
  virtual int windowWidth() const { return 0; }
  virtual int windowHeight() const { return 0; }
  // Shows framebuffer 0: eglSwapBuffers, then on kms a page flip. At swap
  // interval 1 it waits for the previous frame to be taken (vsync pacing).
  virtual Status swapBuffers() { return platformError("this display has no window to show"); }
  // Frames the window system said were shown: Wayland frame callbacks,
  // KMS page-flip events, X11 swaps that returned (X has no such event
  // without the Present extension). 0 without a window.
  virtual std::uint64_t framesPresented() const { return 0; }
  // Handles pending window-system events without blocking.
  virtual Status pollEvents() { return {}; }
  // The window system asked the window to close (xdg_toplevel.close,
  // WM_DELETE_WINDOW).
  virtual bool closeRequested() const { return false; }
  // The pointer and key events pollEvents() has gathered since the last
  // call, oldest first, at most InputQueue::kMax (x11 and wayland; none
  // elsewhere).
  std::vector<InputEvent> takeInput() { return input_.take(); }
  // The window's title, where there is one.
  virtual void setTitle(const std::string& /*title*/) {}
  // The output's refresh rate where the backend knows it (kms), else 0.
  virtual double refreshHz() const { return 0; }
  // What is shown where: "Virtual-1 1280x800@60 on /dev/dri/card0".
  virtual std::string outputName() const { return ""; }

  const Caps& caps() const { return caps_; }
  const GlExt& ext() const { return ext_; }
  const EglInfo& egl() const { return egl_; }

 protected:
  Display() = default;
  Caps caps_;
  GlExt ext_;
  EglInfo egl_;
  ContextReset reset_ = ContextReset::none;  // seen (or injected), until a new context
  InputQueue input_;                          // pollEvents' gathered input (takeInput)
};

}  // namespace lucent
