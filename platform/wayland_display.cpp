#include "platform/wayland_display.hpp"

#include <linux/input-event-codes.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <set>
#include <string>

#include <wayland-client.h>
#include <wayland-egl.h>
#include <xkbcommon/xkbcommon.h>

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
    releaseInput(true, true);
    if (seat_) wl_seat_destroy(seat_);
    if (xkb_) xkb_context_unref(xkb_);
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

  void setTitle(const std::string& title) override { xdg_toplevel_set_title(toplevel_, title.c_str()); }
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
    else if (std::strcmp(iface, wl_seat_interface.name) == 0 && !self->seat_) {
      // Version 5: pointer frames and discrete axes are listed, value120 (8) is not.
      self->seat_ = static_cast<wl_seat*>(wl_registry_bind(reg, name, &wl_seat_interface, std::min(version, 5u)));
      wl_seat_add_listener(self->seat_, &kSeatListener, self);
    } else if (std::strcmp(iface, wl_output_interface.name) == 0 && !self->output_) {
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
  // Input (`lucent view`): the seat's pointer and keyboard, as InputEvents
  // in surface pixels from the top left (what X11's are). Keys go through
  // the keymap the compositor sends (xkbcommon), so a layout and Shift give
  // the characters they show.
  void releaseInput(bool pointer, bool keyboard) {
    if (pointer && pointer_) wl_pointer_destroy(pointer_), pointer_ = nullptr;
    if (keyboard && keyboard_) {
      wl_keyboard_destroy(keyboard_), keyboard_ = nullptr;
      setKeymap(nullptr);
    }
  }
  // The keymap keys are read through (owned), and a fresh state of it.
  void setKeymap(xkb_keymap* keymap) {
    if (xkb_state_) xkb_state_unref(xkb_state_);
    if (keymap_) xkb_keymap_unref(keymap_);
    keymap_ = keymap;
    xkb_state_ = keymap ? xkb_state_new(keymap) : nullptr;
  }
  // The compositor's keymap (XKB text in a shared fd), or null.
  xkb_keymap* readKeymap(uint32_t format, int32_t fd, uint32_t size) {
    if (format != WL_KEYBOARD_KEYMAP_FORMAT_XKB_V1) return nullptr;
    if (!xkb_ && !(xkb_ = xkb_context_new(XKB_CONTEXT_NO_FLAGS))) return nullptr;
    void* text = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (text == MAP_FAILED) return nullptr;
    const char* chars = static_cast<const char*>(text);
    xkb_keymap* keymap = xkb_keymap_new_from_buffer(xkb_, chars, strnlen(chars, size), XKB_KEYMAP_FORMAT_TEXT_V1,
                                                    XKB_KEYMAP_COMPILE_NO_FLAGS);
    munmap(text, size);
    return keymap;
  }
  static void seatCapabilities(void* data, wl_seat* seat, uint32_t caps) {
    auto* self = static_cast<WaylandDisplay*>(data);
    const bool pointer = caps & WL_SEAT_CAPABILITY_POINTER, keyboard = caps & WL_SEAT_CAPABILITY_KEYBOARD;
    self->releaseInput(!pointer, !keyboard);
    if (pointer && !self->pointer_) {
      self->pointer_ = wl_seat_get_pointer(seat);
      wl_pointer_add_listener(self->pointer_, &kPointerListener, self);
    }
    if (keyboard && !self->keyboard_) {
      self->keyboard_ = wl_seat_get_keyboard(seat);
      wl_keyboard_add_listener(self->keyboard_, &kKeyboardListener, self);
    }
  }
  static void seatName(void*, wl_seat*, const char*) {}
  void pushPointer(InputEvent::Kind kind, int button = 0, int scroll = 0) {
    InputEvent in;
    in.kind = kind, in.x = pointer_x_, in.y = pointer_y_, in.button = button, in.scroll = scroll;
    input_.push(in);
  }
  static void pointerEnter(void* data, wl_pointer*, uint32_t, wl_surface*, wl_fixed_t x, wl_fixed_t y) {
    auto* self = static_cast<WaylandDisplay*>(data);
    self->pointer_x_ = wl_fixed_to_int(x), self->pointer_y_ = wl_fixed_to_int(y);
  }
  static void pointerLeave(void*, wl_pointer*, uint32_t, wl_surface*) {}
  static void pointerMotion(void* data, wl_pointer*, uint32_t, wl_fixed_t x, wl_fixed_t y) {
    auto* self = static_cast<WaylandDisplay*>(data);
    self->pointer_x_ = wl_fixed_to_int(x), self->pointer_y_ = wl_fixed_to_int(y);
    self->pushPointer(InputEvent::Kind::motion);
  }
  static void pointerButton(void* data, wl_pointer*, uint32_t, uint32_t, uint32_t button, uint32_t state) {
    // evdev's codes, numbered as X11's buttons.
    const int b = button == BTN_LEFT ? 1 : button == BTN_MIDDLE ? 2 : button == BTN_RIGHT ? 3 : 0;
    if (b == 0) return;
    static_cast<WaylandDisplay*>(data)->pushPointer(
        state == WL_POINTER_BUTTON_STATE_PRESSED ? InputEvent::Kind::press : InputEvent::Kind::release, b);
  }
  static void pointerAxis(void* data, wl_pointer*, uint32_t, uint32_t axis, wl_fixed_t value) {
    // Positive is down (towards the user); a notch is one event.
    if (axis != WL_POINTER_AXIS_VERTICAL_SCROLL || value == 0) return;
    static_cast<WaylandDisplay*>(data)->pushPointer(InputEvent::Kind::scroll, 0, value < 0 ? 1 : -1);
  }
  static void pointerFrame(void*, wl_pointer*) {}
  static void pointerAxisSource(void*, wl_pointer*, uint32_t) {}
  static void pointerAxisStop(void*, wl_pointer*, uint32_t, uint32_t) {}
  static void pointerAxisDiscrete(void*, wl_pointer*, uint32_t, int32_t) {}
  static void pointerAxisValue120(void*, wl_pointer*, uint32_t, int32_t) {}
  static void keyboardKeymap(void* data, wl_keyboard*, uint32_t format, int32_t fd, uint32_t size) {
    auto* self = static_cast<WaylandDisplay*>(data);
    // A keymap that cannot be read keeps the last one (none: keys unread), not the window.
    if (xkb_keymap* keymap = self->readKeymap(format, fd, size)) self->setKeymap(keymap);
    close(fd);
  }
  static void keyboardEnter(void*, wl_keyboard*, uint32_t, wl_surface*, wl_array*) {}
  static void keyboardLeave(void*, wl_keyboard*, uint32_t, wl_surface*) {}
  static void keyboardKey(void* data, wl_keyboard*, uint32_t, uint32_t, uint32_t key, uint32_t state) {
    auto* self = static_cast<WaylandDisplay*>(data);
    if (state != WL_KEYBOARD_KEY_STATE_PRESSED || !self->xkb_state_) return;
    const xkb_keycode_t code = key + 8;  // evdev's code, as xkb numbers keys
    InputEvent in;
    in.kind = InputEvent::Kind::key;
    in.x = self->pointer_x_, in.y = self->pointer_y_;
    char text[8] = {};
    if (xkb_state_key_get_one_sym(self->xkb_state_, code) == XKB_KEY_Escape)
      in.key = kEscapeKey;
    else if (xkb_state_key_get_utf8(self->xkb_state_, code, text, sizeof text) == 1)
      in.key = text[0];
    if (in.key) self->input_.push(in);
  }
  static void keyboardModifiers(void* data, wl_keyboard*, uint32_t, uint32_t depressed, uint32_t latched,
                                uint32_t locked, uint32_t group) {
    auto* self = static_cast<WaylandDisplay*>(data);
    if (self->xkb_state_) xkb_state_update_mask(self->xkb_state_, depressed, latched, locked, 0, 0, group);
  }
  static void keyboardRepeatInfo(void*, wl_keyboard*, int32_t, int32_t) {}

  // Events of later versions than bound: never sent, listed for the struct.
  static void toplevelBounds(void*, xdg_toplevel*, int32_t, int32_t) {}
  static void toplevelCapabilities(void*, xdg_toplevel*, wl_array*) {}

  static constexpr wl_registry_listener kRegistryListener = {global, globalRemove};
  static constexpr xdg_wm_base_listener kWmBaseListener = {ping};
  static constexpr xdg_surface_listener kXdgSurfaceListener = {surfaceConfigure};
  static constexpr xdg_toplevel_listener kToplevelListener = {toplevelConfigure, toplevelClose, toplevelBounds,
                                                                    toplevelCapabilities};
  static constexpr wl_callback_listener kFrameListener = {frameDone};
  static constexpr wl_seat_listener kSeatListener = {seatCapabilities, seatName};
  static constexpr wl_pointer_listener kPointerListener = {
      pointerEnter, pointerLeave, pointerMotion, pointerButton, pointerAxis,
      pointerFrame, pointerAxisSource, pointerAxisStop, pointerAxisDiscrete, pointerAxisValue120};
  static constexpr wl_keyboard_listener kKeyboardListener = {keyboardKeymap, keyboardEnter, keyboardLeave,
                                                             keyboardKey, keyboardModifiers, keyboardRepeatInfo};
  static constexpr wl_output_listener kOutputListener = {outputGeometry, outputMode, outputDone, outputScale,
                                                               outputText, outputText};

  wl_display* wd_ = nullptr;
  wl_registry* registry_ = nullptr;
  wl_compositor* compositor_ = nullptr;
  xdg_wm_base* wm_base_ = nullptr;
  wl_output* output_ = nullptr;
  wl_seat* seat_ = nullptr;
  wl_pointer* pointer_ = nullptr;
  wl_keyboard* keyboard_ = nullptr;
  xkb_context* xkb_ = nullptr;
  xkb_keymap* keymap_ = nullptr;
  xkb_state* xkb_state_ = nullptr;
  int pointer_x_ = 0, pointer_y_ = 0;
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
