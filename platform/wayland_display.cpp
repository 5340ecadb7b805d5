#include "platform/wayland_display.hpp"

#include <poll.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <set>
#include <string>

#include <wayland-client.h>
#include <wayland-egl.h>

#include "platform/egl_display.hpp"
#include "xdg-shell-client-protocol.h"

namespace lucent {

namespace {

// A wl_surface needs a role (here an xdg_toplevel), an acknowledged
// configure and a committed buffer before the compositor shows it; without
// them it never gets frame callbacks and eglSwapBuffers at interval 1 waits
// for one forever.
class WaylandDisplay final : public EglWindowDisplay {
 public:
  WaylandDisplay(EGLDisplay dpy, wl_display* wd) : EglWindowDisplay(dpy, "wayland"), wd_(wd) {
    native_owner_ = std::shared_ptr<void>(wd, [](void* p) { wl_display_disconnect(static_cast<wl_display*>(p)); });
  }

  ~WaylandDisplay() override {
    destroySurface();  // before the wl_egl_window it was made on
    for (wl_callback* cb : frames_) wl_callback_destroy(cb);
    if (egl_window_) wl_egl_window_destroy(egl_window_);
    if (toplevel_) xdg_toplevel_destroy(toplevel_);
    if (xdg_surface_) xdg_surface_destroy(xdg_surface_);
    if (surface_wl_) wl_surface_destroy(surface_wl_);
    if (output_) wl_output_destroy(output_);
    if (wm_base_) xdg_wm_base_destroy(wm_base_);
    if (compositor_) wl_compositor_destroy(compositor_);
    if (registry_) wl_registry_destroy(registry_);
    wl_display_flush(wd_);
  }

  Status init(const DisplayDesc& desc) {
    registry_ = wl_display_get_registry(wd_);
    wl_registry_add_listener(registry_, &kRegistryListener, this);
    if (wl_display_roundtrip(wd_) < 0) return lost("listing globals");
    if (!compositor_) return platformError("Wayland: the compositor offers no wl_compositor");
    if (!wm_base_)
      return platformError("Wayland: the compositor offers no xdg_wm_base (xdg-shell); lucent needs it for a window");
    xdg_wm_base_add_listener(wm_base_, &kWmBaseListener, this);

    surface_wl_ = wl_compositor_create_surface(compositor_);
    xdg_surface_ = xdg_wm_base_get_xdg_surface(wm_base_, surface_wl_);
    xdg_surface_add_listener(xdg_surface_, &kXdgSurfaceListener, this);
    toplevel_ = xdg_surface_get_toplevel(xdg_surface_);
    xdg_toplevel_add_listener(toplevel_, &kToplevelListener, this);
    xdg_toplevel_set_title(toplevel_, desc.title ? desc.title : "lucent");
    xdg_toplevel_set_app_id(toplevel_, "lucent");
    if (desc.fullscreen) xdg_toplevel_set_fullscreen(toplevel_, nullptr);
    // The first commit has no buffer: it asks for the first configure.
    wl_surface_commit(surface_wl_);
    while (!configured_)
      if (wl_display_dispatch(wd_) < 0) return lost("waiting for the window's first configure");
    if (close_requested_) return platformError("Wayland: the compositor closed the window before it was shown");

    width_ = pending_w_ > 0 ? pending_w_ : (desc.width > 0 ? desc.width : kDefaultWidth);
    height_ = pending_h_ > 0 ? pending_h_ : (desc.height > 0 ? desc.height : kDefaultHeight);
    egl_window_ = wl_egl_window_create(surface_wl_, width_, height_);
    if (!egl_window_) return platformError("Wayland: wl_egl_window_create failed");

    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_WINDOW_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                              EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                              EGL_DEPTH_SIZE, 16, EGL_NONE};
    if (Status s = chooseConfig(attribs, 0, "wayland"); !s) return s;
    if (Status s = createContext(); !s) return s;
    // EGL never waits (see swapBuffers).
    if (Status s = makeWindowSurface(egl_window_, 0); !s) return s;
    interval_ = desc.swap_interval;
    probe();
    return {};
  }

  Backend backend() const override { return Backend::wayland; }

  Status swapBuffers() override {
    // Pacing is ours, not Mesa's: EGL's own wait for a frame callback has no
    // timeout, and a surface the compositor does not show (no role, or a
    // shell that never maps it) would block it forever. At interval 1 wait
    // for the previous frame's callback (the compositor's repaint, its
    // vsync), at most kFrameTimeoutMs.
    if (interval_ > 0 && !frames_.empty()) {
      if (Status s = waitFrame(); !s) return s;
    }
    wl_callback* cb = wl_surface_frame(surface_wl_);
    wl_callback_add_listener(cb, &kFrameListener, this);
    frames_.insert(cb);
    if (Status s = swapEgl(); !s) return s;
    return pollEvents();
  }

  Status pollEvents() override {
    while (wl_display_prepare_read(wd_) != 0)
      if (wl_display_dispatch_pending(wd_) < 0) return lost("dispatching events");
    wl_display_flush(wd_);
    pollfd p{wl_display_get_fd(wd_), POLLIN, 0};
    if (poll(&p, 1, 0) > 0) {
      if (wl_display_read_events(wd_) < 0) return lost("reading events");
    } else {
      wl_display_cancel_read(wd_);
    }
    if (wl_display_dispatch_pending(wd_) < 0) return lost("dispatching events");
    if (resized_) {
      resized_ = false;
      wl_egl_window_resize(egl_window_, width_, height_, 0, 0);
    }
    return {};
  }

  double refreshHz() const override { return refresh_mhz_ / 1000.0; }
  static constexpr int kFrameTimeoutMs = 3000;
  std::string outputName() const override {
    const char* env = std::getenv("WAYLAND_DISPLAY");
    return std::string("xdg_toplevel on ") + (env ? env : "wayland-0");
  }

 private:
  // Dispatches until every frame callback asked for has come, or fails
  // after kFrameTimeoutMs without one.
  Status waitFrame() {
    const std::uint64_t before = presented_;
    int waited = 0;
    while (!frames_.empty()) {
      while (wl_display_prepare_read(wd_) != 0)
        if (wl_display_dispatch_pending(wd_) < 0) return lost("waiting for a frame callback");
      if (frames_.empty()) {
        wl_display_cancel_read(wd_);
        break;
      }
      wl_display_flush(wd_);
      pollfd p{wl_display_get_fd(wd_), POLLIN, 0};
      const int r = poll(&p, 1, 100);
      if (r > 0) {
        if (wl_display_read_events(wd_) < 0) return lost("waiting for a frame callback");
      } else {
        wl_display_cancel_read(wd_);
        if (r == 0 && (waited += 100) >= kFrameTimeoutMs)
          return platformError("Wayland: the compositor sent no frame callback in " +
                               std::to_string(kFrameTimeoutMs / 1000) + " s (" + std::to_string(before) +
                               " frames shown so far): it is not showing the window");
      }
      if (wl_display_dispatch_pending(wd_) < 0) return lost("waiting for a frame callback");
      if (close_requested_) break;
    }
    return {};
  }

  Status lost(const char* during) {
    const int e = wl_display_get_error(wd_);
    return platformError(std::string("Wayland: the connection failed while ") + during +
                         (e ? std::string(" (") + std::strerror(e) + ")" : std::string()));
  }

  static void global(void* data, wl_registry* reg, uint32_t name, const char* iface, uint32_t version) {
    auto* self = static_cast<WaylandDisplay*>(data);
    if (std::strcmp(iface, wl_compositor_interface.name) == 0 && !self->compositor_)
      self->compositor_ = static_cast<wl_compositor*>(
          wl_registry_bind(reg, name, &wl_compositor_interface, std::min(version, 4u)));
    else if (std::strcmp(iface, xdg_wm_base_interface.name) == 0 && !self->wm_base_)
      self->wm_base_ = static_cast<xdg_wm_base*>(wl_registry_bind(reg, name, &xdg_wm_base_interface, 1));
    else if (std::strcmp(iface, wl_output_interface.name) == 0 && !self->output_) {
      self->output_ = static_cast<wl_output*>(wl_registry_bind(reg, name, &wl_output_interface, 1));
      wl_output_add_listener(self->output_, &kOutputListener, self);
    }
  }
  static void globalRemove(void*, wl_registry*, uint32_t) {}
  static void ping(void*, xdg_wm_base* base, uint32_t serial) { xdg_wm_base_pong(base, serial); }
  static void surfaceConfigure(void* data, xdg_surface* s, uint32_t serial) {
    xdg_surface_ack_configure(s, serial);
    static_cast<WaylandDisplay*>(data)->configured_ = true;
  }
  static void toplevelConfigure(void* data, xdg_toplevel*, int32_t w, int32_t h, wl_array*) {
    auto* self = static_cast<WaylandDisplay*>(data);
    self->pending_w_ = w;
    self->pending_h_ = h;
    // After the window exists, a new size (0: ours to choose) resizes it.
    if (self->egl_window_ && w > 0 && h > 0 && (w != self->width_ || h != self->height_)) {
      self->width_ = w;
      self->height_ = h;
      self->resized_ = true;
    }
  }
  static void toplevelClose(void* data, xdg_toplevel*) { static_cast<WaylandDisplay*>(data)->close_requested_ = true; }
  static void frameDone(void* data, wl_callback* cb, uint32_t) {
    auto* self = static_cast<WaylandDisplay*>(data);
    self->frames_.erase(cb);
    wl_callback_destroy(cb);
    ++self->presented_;
  }
  static void outputGeometry(void*, wl_output*, int32_t, int32_t, int32_t, int32_t, int32_t, const char*,
                             const char*, int32_t) {}
  static void outputMode(void* data, wl_output*, uint32_t flags, int32_t, int32_t, int32_t refresh) {
    if (flags & WL_OUTPUT_MODE_CURRENT) static_cast<WaylandDisplay*>(data)->refresh_mhz_ = refresh;
  }
  static void outputDone(void*, wl_output*) {}
  static void outputScale(void*, wl_output*, int32_t) {}
  static void outputText(void*, wl_output*, const char*) {}
  // Events of later versions than bound: never sent, listed for the struct.
  static void toplevelBounds(void*, xdg_toplevel*, int32_t, int32_t) {}
  static void toplevelCapabilities(void*, xdg_toplevel*, wl_array*) {}

  static constexpr wl_registry_listener kRegistryListener = {global, globalRemove};
  static constexpr xdg_wm_base_listener kWmBaseListener = {ping};
  static constexpr xdg_surface_listener kXdgSurfaceListener = {surfaceConfigure};
  static constexpr xdg_toplevel_listener kToplevelListener = {toplevelConfigure, toplevelClose, toplevelBounds,
                                                                    toplevelCapabilities};
  static constexpr wl_callback_listener kFrameListener = {frameDone};
  static constexpr wl_output_listener kOutputListener = {outputGeometry, outputMode, outputDone, outputScale,
                                                               outputText, outputText};

  wl_display* wd_ = nullptr;
  wl_registry* registry_ = nullptr;
  wl_compositor* compositor_ = nullptr;
  xdg_wm_base* wm_base_ = nullptr;
  wl_output* output_ = nullptr;
  wl_surface* surface_wl_ = nullptr;
  xdg_surface* xdg_surface_ = nullptr;
  xdg_toplevel* toplevel_ = nullptr;
  wl_egl_window* egl_window_ = nullptr;
  std::set<wl_callback*> frames_;
  bool configured_ = false;
  bool resized_ = false;
  int pending_w_ = 0, pending_h_ = 0;
  int refresh_mhz_ = 0;
  int interval_ = 1;
};

}  // namespace

Result<std::unique_ptr<Display>> createWaylandDisplay(const DisplayDesc& desc) {
  wl_display* wd = wl_display_connect(nullptr);
  if (!wd) {
    const char* name = std::getenv("WAYLAND_DISPLAY");
    return platformError(std::string("Wayland: cannot connect to '") + (name ? name : "wayland-0") +
                         "' (is a compositor running, and XDG_RUNTIME_DIR and WAYLAND_DISPLAY set?)");
  }
  auto dpy = openEglDisplay(EGL_PLATFORM_WAYLAND_KHR, wd, "EGL_KHR_platform_wayland", "wayland");
  if (!dpy) {
    wl_display_disconnect(wd);
    return dpy.error();
  }
  auto display = std::make_unique<WaylandDisplay>(*dpy, wd);
  if (Status s = display->init(desc); !s) return s.error();
  return Result<std::unique_ptr<Display>>(std::move(display));
}

}  // namespace lucent
