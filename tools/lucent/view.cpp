#include "tools/lucent/view.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "lighting/image_metrics.hpp"
#include "lighting/method.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "render/renderer.hpp"
#include "tools/lucent/common.hpp"
#include "tools/lucent/kiosk.hpp"
#include "tools/lucent/usage.hpp"

namespace lucent::tools {

namespace {

using Clock = std::chrono::steady_clock;

// The camera as an orbit about its target: distance, yaw about +y, pitch.
struct Orbit {
  glm::dvec3 target{0};
  double distance = 1, yaw = 0, pitch = 0;
  static Orbit of(const render::Camera& c) {
    Orbit o;
    o.target = c.target;
    const glm::dvec3 d = c.position - c.target;
    o.distance = std::max(glm::length(d), 1e-6);
    o.yaw = std::atan2(d.x, d.z);
    o.pitch = std::asin(std::clamp(d.y / o.distance, -1.0, 1.0));
    return o;
  }
  glm::dvec3 offset() const {
    return distance * glm::dvec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  }
  void applyTo(render::Camera& c) const {
    c.target = target;
    c.position = target + offset();
    c.up = {0, 1, 0};
  }
};

// Seconds since the epoch of the file's last change, or -1.
double modifiedAt(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return -1;
  return double(st.st_mtim.tv_sec) + 1e-9 * double(st.st_mtim.tv_nsec);
}


// What a line on stdout says of each change, for scripts and the tests.
void say(const std::string& line) {
  std::printf("view: %s\n", line.c_str());
  std::fflush(stdout);
}

std::string vec(const glm::dvec3& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.3f, %.3f, %.3f)", v.x, v.y, v.z);
  return b;
}

}  // namespace

int runView(const ViewOptions& opt) {
  Backend backend = Backend::x11;
  if (!parseBackend(opt.platform, &backend) || (backend != Backend::x11 && backend != Backend::wayland))
    return fail(usageError("--platform: expected x11 or wayland, got '" + opt.platform + "'" + seeHelp("view")));
  auto method0 = render::parseMethod(opt.method);
  if (!method0) return fail(usageError("--method: " + unknownWord("method", opt.method, methodWords()) + seeHelp("view")));
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  if (!opt.screenshot.empty())
    if (Status s = assets::checkOutputPath(opt.screenshot); !s) return fail(s.error());
  auto costs = profileOrDefault(opt.profile);
  if (!costs) return fail(costs.error());
  auto loaded = assets::loadScene(opt.scene);
  if (!loaded) return fail(loaded.error());
  printWarnings(loaded->warnings);
  render::Scene scene = std::move(*loaded);

  DisplayDesc dd;
  dd.backend = backend;
  dd.width = size->first;
  dd.height = size->second;
  dd.title = "lucent view";
  auto display = Display::create(dd);
  if (!display) return fail(display.error());
  Display& d = **display;
  const int w = d.windowWidth(), h = d.windowHeight();

  // What the keys change; each change makes the renderer again (the camera,
  // budget and target are fixed for a renderer's life).
  const std::vector<std::string> names = methodWords();
  int method_index = int(std::find(names.begin(), names.end(), opt.method) - names.begin());
  render::RendererDesc rdesc;
  rdesc.width = w;
  rdesc.height = h;
  rdesc.costs = *costs;
  rdesc.error_target = 3;
  rdesc.budget = render::kDefaultBudget;
  Orbit orbit = Orbit::of(scene.camera);
  std::unique_ptr<render::Renderer> renderer;
  bool rebuild = true, compare = false;
  std::string error_line;  // a bad edit of the scene file, shown until fixed
  int p999 = -1;           // against the reference, where asked (c)
  const double start_mtime = modifiedAt(opt.scene);
  double mtime = start_mtime;
  Clock::time_point last_check = Clock::now();
  const Clock::time_point start = Clock::now();
  // The pointer: which button is down, and where it was.
  int dragging = 0, last_x = 0, last_y = 0;
  std::string title_state;  // the title as last sent, its frame time left out
  Clock::time_point title_at{};
  double frame_ms = 0;
  int frame = 0;
  say("showing " + opt.scene + " with " + names[size_t(method_index)] + ", " + std::to_string(w) + "x" +
      std::to_string(h) + "; keys: m/M method, b/B budget, e/E error target, c p99.9, r reload, q quit");
  for (;; ++frame) {
    if (opt.frames > 0 && frame >= opt.frames) break;
    if (opt.seconds > 0 && std::chrono::duration<double>(Clock::now() - start).count() >= opt.seconds) break;
    if (Status e = d.pollEvents(); !e) return fail(e.error());
    if (d.closeRequested()) break;
    bool quit = false, camera_moved = false;
    for (const InputEvent& in : d.takeInput()) {
      switch (in.kind) {
        case InputEvent::Kind::press:
          dragging = in.button, last_x = in.x, last_y = in.y;
          break;
        case InputEvent::Kind::release:
          dragging = 0;
          break;
        case InputEvent::Kind::motion: {
          const int dx = in.x - last_x, dy = in.y - last_y;
          last_x = in.x, last_y = in.y;
          if (dragging == 1) {  // orbit
            orbit.yaw -= 0.01 * dx;
            orbit.pitch = std::clamp(orbit.pitch + 0.01 * dy, -1.5, 1.5);
            camera_moved = camera_moved || dx || dy;
          } else if (dragging == 2 || dragging == 3) {  // pan in the view plane
            const glm::dvec3 back = glm::normalize(orbit.offset());
            const glm::dvec3 right = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), back));
            const glm::dvec3 up = glm::cross(back, right);
            orbit.target += 0.002 * orbit.distance * (-double(dx) * right + double(dy) * up);
            camera_moved = camera_moved || dx || dy;
          }
          break;
        }
        case InputEvent::Kind::scroll:
          orbit.distance *= std::pow(0.9, in.scroll);
          camera_moved = true;
          break;
        case InputEvent::Kind::key: {
          const int n = int(names.size());
          switch (in.key) {
            case 'q': case kEscapeKey: quit = true; break;
            case 'm': method_index = (method_index + 1) % n; say("method " + names[size_t(method_index)]); break;
            case 'M': method_index = (method_index + n - 1) % n; say("method " + names[size_t(method_index)]); break;
            case 'b': rdesc.budget = std::max(1, rdesc.budget - 1), rebuild = true; say("budget " + std::to_string(rdesc.budget)); break;
            case 'B': rdesc.budget = std::min(1024, rdesc.budget + 1), rebuild = true; say("budget " + std::to_string(rdesc.budget)); break;
            case 'e': rdesc.error_target = std::max(0.5, rdesc.error_target - 0.5), rebuild = true; say("error target " + std::to_string(rdesc.error_target).substr(0, 4)); break;
            case 'E': rdesc.error_target = std::min(255.0, rdesc.error_target + 0.5), rebuild = true; say("error target " + std::to_string(rdesc.error_target).substr(0, 4)); break;
            case 'c': compare = !compare, p999 = -1; say(compare ? "comparing with the reference" : "not comparing"); break;
            case 'r': mtime = -2; break;  // reload now
            case '+': case '=': orbit.distance *= 0.9, camera_moved = true; break;
            case '-': orbit.distance /= 0.9, camera_moved = true; break;
            default: break;
          }
          p999 = -1;
          break;
        }
      }
    }
    if (quit) break;
    if (camera_moved) {
      orbit.applyTo(scene.camera);
      rebuild = true, p999 = -1;
      say("camera position " + vec(scene.camera.position) + " target " + vec(scene.camera.target));
    }
    // The scene file: read again when it changes (checked 4 times a second).
    if (mtime == -2 || std::chrono::duration<double>(Clock::now() - last_check).count() > 0.25) {
      last_check = Clock::now();
      const double now = modifiedAt(opt.scene);
      if (now != mtime) {
        mtime = now;
        auto again = assets::loadScene(opt.scene);
        if (!again) {
          error_line = again.error().message;
          std::fprintf(stderr, "lucent: %s\n", error_line.c_str());
        } else {
          printWarnings(again->warnings);
          renderer.reset();  // it holds the old scene
          const render::Camera kept = scene.camera;
          scene = std::move(*again);
          scene.camera = kept;  // the view's camera stays where the user left it
          error_line.clear();
          rebuild = true, p999 = -1;
          say("reloaded " + opt.scene);
        }
      }
    }
    if (rebuild) {
      renderer.reset();
      auto r = render::Renderer::create(d, scene, rdesc);
      if (!r) return fail(r.error());
      renderer = std::move(*r);
      printWarnings(renderer->warnings());
      rebuild = false;
    }
    const render::Method method = *render::parseMethod(names[size_t(method_index)]);
    // Where asked, the reference at this frame first; the method's frame,
    // shown, is compared with it after.
    std::optional<ReferenceImage> want;
    if (compare && p999 < 0) {
      auto ref = renderReference(*renderer, frame);
      if (!ref) return fail(ref.error());
      want = std::move(*ref);
    }
    const Clock::time_point t0 = Clock::now();
    if (Status s = renderer->render(method, frame); !s) return fail(s.error());
    if (Status s = renderer->present(w, h); !s) return fail(s.error());
    glFinish();
    frame_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (want) {
      p999 = render::compareImages(renderer->readback(), want->image, want->covered).p999;
      say("p99.9 " + std::to_string(p999) + " against the reference");
    }
    if (Status s = d.swapBuffers(); !s) return fail(s.error());
    // The heads-up line, in the title: sent to the X server when it says
    // something new, and for the frame time alone at most 4 times a second.
    const std::string head = "lucent view: " + opt.scene + " | " + names[size_t(method_index)] + ", ";
    char tail[160];
    std::snprintf(tail, sizeof tail, ", %llu passes | budget %d, target %.1f%s",
                  static_cast<unsigned long long>(renderer->frameCounters().passes), rdesc.budget, rdesc.error_target,
                  compare && p999 >= 0 ? (" | p99.9 " + std::to_string(p999)).c_str() : "");
    const std::string state = error_line.empty() ? head + tail : "lucent view: " + error_line;
    if (state != title_state || Clock::now() - title_at > std::chrono::milliseconds(250)) {
      char ms[32];
      std::snprintf(ms, sizeof ms, "%.1f ms", frame_ms);
      d.setTitle(error_line.empty() ? head + ms + tail : state);
      title_state = state, title_at = Clock::now();
    }
  }
  // The last frame as shown: the renderer's target holds it still.
  if (!opt.screenshot.empty() && renderer) {
    if (Status s = renderer->present(w, h); !s) return fail(s.error());
    if (Status s = assets::writePng(opt.screenshot, readWindow(w, h)); !s) return fail(s.error());
  }
  return 0;
}

}  // namespace lucent::tools
