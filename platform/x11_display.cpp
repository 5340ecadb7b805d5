#include "platform/x11_display.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "platform/egl_display.hpp"

// Xlib last: it defines Status, Bool, None and Success as macros.
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/keysym.h>
#undef Status

namespace lucent {

namespace {

class X11Display final : public EglWindowDisplay {
 public:
  // The connection is closed after eglTerminate, which still uses it.
  X11Display(EGLDisplay dpy, ::Display* x) : EglWindowDisplay(dpy, "x11"), x_(x) {
    native_owner_ = std::shared_ptr<void>(x, [](void* p) { XCloseDisplay(static_cast<::Display*>(p)); });
  }

  ~X11Display() override {
    destroySurface();  // before the window it was made on
    if (window_) XDestroyWindow(x_, window_);
    if (colormap_) XFreeColormap(x_, colormap_);
  }

  Status init(const DisplayDesc& desc) {
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_WINDOW_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                              EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                              EGL_DEPTH_SIZE, 16, EGL_NONE};
    if (Status s = chooseConfig(attribs, 0, "x11"); !s) return s;
    EGLint visualId = 0;
    eglGetConfigAttrib(dpy_, config_, EGL_NATIVE_VISUAL_ID, &visualId);
    XVisualInfo tmpl{};
    tmpl.visualid = static_cast<VisualID>(visualId);
    int n = 0;
    XVisualInfo* vi = XGetVisualInfo(x_, VisualIDMask, &tmpl, &n);
    if (!vi || n < 1) return platformError("X11: no visual for the EGL config (visual 0x" + hex(visualId) + ")");
    const int screen = DefaultScreen(x_);
    const Window root = RootWindow(x_, screen);
    width_ = desc.width > 0 ? desc.width : kDefaultWidth;
    height_ = desc.height > 0 ? desc.height : kDefaultHeight;
    if (desc.fullscreen) {
      width_ = DisplayWidth(x_, screen);
      height_ = DisplayHeight(x_, screen);
    }
    colormap_ = XCreateColormap(x_, root, vi->visual, AllocNone);
    XSetWindowAttributes wa{};
    wa.colormap = colormap_;
    wa.background_pixel = 0;
    wa.border_pixel = 0;
    // Pointer and keys for lucent view; a kiosk reads none of them.
    wa.event_mask = StructureNotifyMask | ExposureMask | ButtonPressMask | ButtonReleaseMask | PointerMotionMask |
                    KeyPressMask;
    window_ = XCreateWindow(x_, root, 0, 0, static_cast<unsigned>(width_), static_cast<unsigned>(height_), 0,
                            vi->depth, InputOutput, vi->visual, CWColormap | CWBackPixel | CWBorderPixel | CWEventMask,
                            &wa);
    XFree(vi);
    if (!window_) return platformError("X11: XCreateWindow failed");
    XStoreName(x_, window_, desc.title ? desc.title : "lucent");
    delete_ = XInternAtom(x_, "WM_DELETE_WINDOW", False);
    XSetWMProtocols(x_, window_, &delete_, 1);
    if (desc.fullscreen) {
      // EWMH: a window manager that honours it keeps the window fullscreen.
      Atom state = XInternAtom(x_, "_NET_WM_STATE", False);
      Atom full = XInternAtom(x_, "_NET_WM_STATE_FULLSCREEN", False);
      XChangeProperty(x_, window_, state, XA_ATOM, 32, PropModeReplace, reinterpret_cast<unsigned char*>(&full), 1);
    }
    XMapWindow(x_, window_);
    // Frames drawn before the window is mapped are lost.
    for (XEvent e;;) {
      XWindowEvent(x_, window_, StructureNotifyMask, &e);
      if (e.type == MapNotify) break;
    }
    if (Status s = createContext(); !s) return s;
    if (Status s = makeWindowSurface(&window_, desc.swap_interval); !s) return s;
    probe();
    return {};
  }

  Backend backend() const override { return Backend::x11; }

  Status swapBuffers() override {
    if (Status s = swapEgl(); !s) return s;
    ++presented_;
    return pollEvents();
  }

  Status pollEvents() override {
    while (XPending(x_)) {
      XEvent e;
      XNextEvent(x_, &e);
      if (e.type == ClientMessage && static_cast<Atom>(e.xclient.data.l[0]) == delete_) close_requested_ = true;
      if (e.type == DestroyNotify) close_requested_ = true;
      InputEvent in;
      if (e.type == ButtonPress || e.type == ButtonRelease) {
        in.x = e.xbutton.x, in.y = e.xbutton.y;
        if (e.xbutton.button == Button4 || e.xbutton.button == Button5) {
          if (e.type == ButtonRelease) continue;  // a wheel notch is a press and a release
          in.kind = InputEvent::Kind::scroll;
          in.scroll = e.xbutton.button == Button4 ? 1 : -1;
        } else {
          in.kind = e.type == ButtonPress ? InputEvent::Kind::press : InputEvent::Kind::release;
          in.button = int(e.xbutton.button);
        }
        input_.push(in);
      } else if (e.type == MotionNotify) {
        in.kind = InputEvent::Kind::motion;
        in.x = e.xmotion.x, in.y = e.xmotion.y;
        input_.push(in);
      } else if (e.type == KeyPress) {
        char text[8] = {};
        KeySym sym = 0;
        const int n = XLookupString(&e.xkey, text, sizeof text, &sym, nullptr);
        in.kind = InputEvent::Kind::key;
        in.x = e.xkey.x, in.y = e.xkey.y;
        in.key = sym == XK_Escape ? kEscapeKey : n == 1 ? text[0] : 0;
        if (in.key) input_.push(in);
      }
    }
    return {};
  }

  void setTitle(const std::string& title) override {
    XStoreName(x_, window_, title.c_str());
    XFlush(x_);
  }

  std::string outputName() const override {
    const char* name = DisplayString(x_);
    return std::string("X11 window 0x") + hex(static_cast<long>(window_)) + " on " + (name ? name : "?");
  }

 private:
  static std::string hex(long v) {
    char b[32];
    std::snprintf(b, sizeof b, "%lx", v);
    return b;
  }
  ::Display* x_ = nullptr;
  Window window_ = 0;
  Colormap colormap_ = 0;
  Atom delete_ = 0;
};

}  // namespace

Result<std::unique_ptr<Display>> createX11Display(const DisplayDesc& desc) {
  const char* name = std::getenv("DISPLAY");
  ::Display* x = XOpenDisplay(nullptr);
  if (!x)
    return platformError(std::string("X11: cannot open display '") + (name ? name : "") +
                         "' (is an X server running, and DISPLAY set?)");
  auto dpy = openEglDisplay(EGL_PLATFORM_X11_KHR, x, "EGL_KHR_platform_x11", "x11");
  if (!dpy) {
    XCloseDisplay(x);
    return dpy.error();
  }
  auto display = std::make_unique<X11Display>(*dpy, x);
  if (Status s = display->init(desc); !s) return s.error();
  return Result<std::unique_ptr<Display>>(std::move(display));
}

}  // namespace lucent
