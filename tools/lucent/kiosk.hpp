#pragma once
// `lucent kiosk`: a scene animated on a display until stopped (docs/deployment.md,
// "Displays and `lucent kiosk`", has the options and the stats).
#include <string>

#include "model/image.hpp"

namespace lucent::tools {

struct KioskOptions {
  std::string scene;
  std::string platform = "surfaceless";
  std::string connector;  // kms
  std::string mode;       // kms: WxH or WxH@Hz
  std::string device;     // kms: /dev/dri/cardN
  std::string method = "auto";
  std::string size = "1280x800";  // surfaceless target and x11/wayland window
  bool fullscreen = false;
  int frames = 0;        // 0: until stopped (or --seconds)
  double seconds = 0;    // 0: until stopped (or --frames)
  double fps = -1;       // -1: 60 on surfaceless, vsync alone on windows; 0: unpaced
  int swap_interval = 1;
  std::string stats;       // final summary as JSON
  std::string screenshot;  // the last frame as shown, PNG
  std::string profile;  // auto's cost profile file; empty: llvmpipe's built in
};

int runKiosk(const KioskOptions& opt);

// Framebuffer 0 (a window's back buffer, before its swap), top row first,
// opaque: what kiosk's and view's --screenshot save.
render::Image readWindow(int w, int h);

}  // namespace lucent::tools
