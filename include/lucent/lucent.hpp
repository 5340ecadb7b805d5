#pragma once
// lucent's app-facing API: load a scene, light it each frame, render, show,
// read stats. Errors are values (lucent/result.hpp); nothing throws.
//
//   lucent::ViewDesc desc;                       // surfaceless, 800 x 480, auto
//   auto view = lucent::View::create("room.json", desc);
//   if (!view) { fprintf(stderr, "%s\n", view.error().message.c_str()); return view.error().exitCode(); }
//   (*view)->setLightColor(0, {1, 0.5, 0.2});
//   if (auto s = (*view)->render(); !s) ...
//   (*view)->savePng("frame.png");
//
// With Platform::current lucent renders in the app's own EGL context and
// window: make the context current, create the view, and each frame call
// render(), then present() into the app's framebuffer and swap as the app
// always does. With x11, wayland or kms lucent makes the window and swap()
// shows it. See examples/ and docs/app-api.md.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lucent/result.hpp"

namespace lucent {

enum class Platform {
  current,      // the app's EGL context, current on this thread
  surfaceless,  // offscreen (EGL_MESA_platform_surfaceless)
  x11,          // a window on $DISPLAY
  wayland,      // an xdg-shell toplevel on $WAYLAND_DISPLAY
  kms,          // GBM/KMS, no compositor
};

// Zero (empty) fields take defaults, as every lucent descriptor does.
struct ViewDesc {
  Platform platform = Platform::surfaceless;
  // The frame's size; 0 x 0: the window's (x11, wayland, kms) or 800 x 480.
  int width = 0;
  int height = 0;
  bool fullscreen = false;  // x11, wayland
  std::string device;       // kms: "/dev/dri/card0"; empty: the first with a screen
  std::string connector;    // kms: "HDMI-A-1" or an index; empty: the first connected
  std::string mode;         // kms: "1280x800" or "1280x800@60"; empty: preferred
  // One of methodNames(); empty: auto.
  std::string method;
  int swap_interval = 1;  // windows: 1 paces swap() to vsync
  // auto's cost profile, a PROFILE.json that `lucent calibrate` wrote on the
  // target device (docs/planner.md, "Costs"); empty: llvmpipe's, built in.
  std::string profile;
};

using Vec3 = std::array<double, 3>;

// A light as the app sees and sets it. Orbiting lights move by themselves
// with the frame number unless setLight gives them a position.
struct LightState {
  Vec3 position{0, 0, 0};
  Vec3 color{1, 1, 1};
  bool on = true;
};

struct FrameStats {
  std::string method;       // as asked ("auto")
  int width = 0, height = 0;
  int frame = 0;            // the frame number last rendered
  double frame_ms = 0;      // the last render() call, CPU side
  std::uint64_t passes = 0, draw_calls = 0;
  std::uint64_t light_map_bytes = 0, texture_bytes = 0, target_bytes = 0;
  std::uint64_t buffer_bytes = 0;  // vertex buffers (Renderer::bufferBytes)
  std::uint64_t frames_shown = 0;  // windows: frames the display said it showed
  std::vector<std::string> warnings;  // what loading or rendering changed to fit the device
};

// The lighting methods ViewDesc::method takes, by name (docs/architecture.md
// says what each does).
std::vector<std::string> methodNames();

class View {
 public:
  // Loads `scene_path` (lucent's JSON scene: docs/scene-format.md) and builds
  // everything on the GPU. Errors: usage (2), input (3: the file), platform (4).
  static Result<std::unique_ptr<View>> create(const std::string& scene_path, const ViewDesc& desc = {});
  ~View();
  View(const View&) = delete;
  View& operator=(const View&) = delete;

  int lightCount() const;
  Result<LightState> light(int index) const;
  Status setLight(int index, const LightState& light);
  Status setLightPosition(int index, const Vec3& position);
  Status setLightColor(int index, const Vec3& color);
  Status setLightOn(int index, bool on);

  // Renders the next frame (or frame `frame`: orbiting lights move with
  // it) into lucent's frame target. After a GPU reset it rebuilds once and
  // renders again.
  Status render(int frame = -1);
  // Draws the last frame over (0, 0, width, height) of `framebuffer` in the
  // current context (0: the window's); width or height 0: the frame's size.
  Status present(int width = 0, int height = 0, unsigned framebuffer = 0);
  // Windows lucent made (x11, wayland, kms): present() and show it.
  Status swap();
  // The window system asked to close the window.
  bool closeRequested();

  int width() const;
  int height() const;
  // The last frame as RGBA8, top row first.
  std::vector<std::uint8_t> readRgba();
  Status savePng(const std::string& path);
  FrameStats stats() const;

 private:
  struct Impl;
  explicit View(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "lucent 0.1.0"
const char* version();

}  // namespace lucent
