#pragma once
// `lucent view`: a scene in an X11 window with an orbit, pan and zoom
// camera, methods, budget and error target on keys, a heads-up line in the
// title, and the scene file reloaded when it changes (docs/command-line.md,
// "lucent view").
#include <string>

namespace lucent::tools {

struct ViewOptions {
  std::string scene;
  std::string platform = "x11";
  std::string method = "auto";
  std::string size = "800x480";
  int frames = 0;          // 0: until closed or q
  double seconds = 0;      // 0: until closed or q
  std::string screenshot;  // the last frame as shown, PNG
  std::string profile;     // auto's cost profile; empty: llvmpipe's built in
};

int runView(const ViewOptions& opt);

}  // namespace lucent::tools
