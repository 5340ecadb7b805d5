#include "tools/lucent/kiosk.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "platform/gl_alloc.hpp"
#include "lighting/method.hpp"
#include "render/renderer.hpp"
#include "tools/lucent/common.hpp"
#include "tools/lucent/usage.hpp"

namespace lucent::tools {

namespace {

volatile sig_atomic_t gStop = 0;
void onSignal(int sig) { gStop = sig; }

using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, size_t(std::ceil(p * double(v.size()))) - (p > 0 ? 1 : 0));
  return v[i];
}


struct Window {  // per-second report
  Clock::time_point start;
  int frames = 0;
  std::vector<double> work_ms;
};

// What the loop ran: the frames it drew, why it ended, each frame's work
// and the intervals between frames, the last frame when asked for.
struct LoopRun {
  int frames = 0;
  double seconds = 0;
  std::string ended = "frames";
  std::vector<double> work, intervals;
  render::Image shot;
};

DisplayDesc displayDescFor(const KioskOptions& opt, Backend backend, std::pair<int, int> size) {
  DisplayDesc dd;
  dd.backend = backend;
  dd.width = size.first;
  dd.height = size.second;
  dd.fullscreen = opt.fullscreen;
  dd.title = "lucent kiosk";
  dd.device = opt.device;
  dd.connector = opt.connector;
  dd.mode = opt.mode;
  dd.swap_interval = opt.swap_interval;
  return dd;
}

// One frame: rendered (rebuilt once after a lost context), presented and
// swapped in a window or finished offscreen; the last one kept for a
// screenshot.
Status drawFrame(const KioskOptions& opt, Display& d, render::Renderer& r, render::Method method, int frame,
                 int w, int h, render::Image& shot) {
  Status s = r.render(method, frame);
  if (!s && r.contextLost()) {
    std::fprintf(stderr, "lucent: warning: %s; rebuilding\n", s.error().message.c_str());
    if (Status rc = d.recreateContext(); !rc) return rc;
    if (Status rb = r.rebuild(); !rb) return rb;
    s = r.render(method, frame);
  }
  if (!s) return s;
  const bool last = opt.frames > 0 && frame + 1 == opt.frames;
  if (d.hasWindow()) {
    if (Status p = r.present(w, h); !p) return p;
    if (last && !opt.screenshot.empty()) shot = readWindow(w, h);
    return d.swapBuffers();
  }
  // Offscreen nothing else waits for the GPU: wait here, so the frame time
  // is the frame's work.
  glFinish();
  if (last && !opt.screenshot.empty()) shot = r.readback();
  return {};
}

// ", N shown" on a screen; offscreen, nothing is shown.
std::string shownText(const Display& d) {
  return d.hasWindow() ? ", " + std::to_string(d.framesPresented()) + " shown" : "";
}

// Frames until --frames, --seconds, a signal or the window's close, paced
// to `fps` (0: by swaps, or unpaced offscreen), with a report each second.
Result<LoopRun> runLoop(const KioskOptions& opt, Display& d, render::Renderer& r, render::Method method, int w,
                        int h, double fps) {
  LoopRun run;
  const Clock::time_point start = Clock::now();
  Clock::time_point next = start, last = start;
  Window second{start, 0, {}};
  int frame = 0;
  for (;; ++frame) {
    if (gStop) {
      run.ended = gStop == SIGINT ? "SIGINT" : "SIGTERM";
      break;
    }
    if (opt.frames > 0 && frame >= opt.frames) break;
    if (opt.seconds > 0 && msBetween(start, Clock::now()) >= opt.seconds * 1000) {
      run.ended = "seconds";
      break;
    }
    const Clock::time_point t0 = Clock::now();
    if (Status s = drawFrame(opt, d, r, method, frame, w, h, run.shot); !s) return s.error();
    // Start of the frame to the end of its swap (with any wait for vsync in
    // it) or of its glFinish.
    run.work.push_back(msBetween(t0, Clock::now()));
    second.work_ms.push_back(run.work.back());
    if (fps > 0) {
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
      if (next < Clock::now()) next = Clock::now();  // late: no catching up in a burst
      std::this_thread::sleep_until(next);
    }
    if (Status e = d.pollEvents(); !e) return e.error();
    if (d.closeRequested()) {
      run.ended = "closed";
      ++frame;
      break;
    }
    const Clock::time_point now = Clock::now();
    if (frame > 0) run.intervals.push_back(msBetween(last, now));
    last = now;
    ++second.frames;
    const double span = msBetween(second.start, now);
    if (span >= 1000) {
      // Frames shown only where there is a screen (offscreen, none is).
      std::fprintf(stderr, "lucent kiosk: %.1f s: %.1f fps, frame %.2f ms (median) %.2f ms (max)%s\n",
                   msBetween(start, now) / 1000, second.frames * 1000 / span, percentile(second.work_ms, 0.5),
                   percentile(second.work_ms, 1.0), shownText(d).c_str());
      second = Window{now, 0, {}};
    }
  }
  run.frames = frame;
  run.seconds = msBetween(start, Clock::now()) / 1000;
  return run;
}

// --stats: the run as JSON.
std::string statsJson(const KioskOptions& opt, Backend backend, Display& d, const render::Renderer& r,
                      render::Method method, int w, int h, double fps, const LoopRun& run) {
  nlohmann::json j;
  j["platform"] = backendName(backend);
  j["output"] = d.hasWindow() ? d.outputName() : "offscreen";
  j["method"] = opt.method;
  j["profile"] = r.desc().costs.name;
  j["width"] = w;
  j["height"] = h;
  j["frames"] = run.frames;
  j["seconds"] = run.seconds;
  j["fps"] = run.seconds > 0 ? run.frames / run.seconds : 0;
  j["ended"] = run.ended;
  j["frames_shown"] = d.framesPresented();
  j["refresh_hz"] = d.refreshHz();
  j["paced_fps"] = fps;
  j["frame_ms"] = {{"median", percentile(run.work, 0.5)}, {"p99", percentile(run.work, 0.99)},
                   {"max", percentile(run.work, 1.0)}};
  j["interval_ms"] = {{"median", percentile(run.intervals, 0.5)}, {"p99", percentile(run.intervals, 0.99)},
                      {"max", percentile(run.intervals, 1.0)}};
  j["gl_renderer"] = d.caps().gl_renderer;
  j["light_map_bytes"] = render::usesLightMaps(method) ? r.lightMapBytes() : 0;
  return j.dump(2) + "\n";
}

}  // namespace

// Framebuffer 0 (the window's back buffer, before its swap), top row first.
render::Image readWindow(int w, int h) {
  render::Image img(w, h);
  std::vector<std::uint8_t> rows(img.rgba.size());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const size_t stride = size_t(w) * 4;
  for (int y = 0; y < h; ++y) std::memcpy(&img.rgba[y * stride], &rows[(h - 1 - y) * stride], stride);
  // A window without alpha reads back whatever; the frame is opaque.
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

int runKiosk(const KioskOptions& opt) {
  Backend backend{};
  if (!parseBackend(opt.platform, &backend))
    return fail(usageError("--platform: unknown platform '" + opt.platform + "' (surfaceless, x11, wayland, kms)" + seeHelp("kiosk")));
  auto method = render::parseMethod(opt.method);
  if (!method) return fail(usageError("--method: " + unknownWord("method", opt.method, methodWords()) + seeHelp("kiosk")));
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  if (!opt.screenshot.empty() && opt.frames <= 0)
    return fail(usageError("--screenshot saves the last of --frames N; give --frames"));
  if (!opt.stats.empty())
    if (Status s = checkTextOutput(opt.stats); !s) return fail(s.error());
  if (!opt.screenshot.empty())
    if (Status s = assets::checkOutputPath(opt.screenshot); !s) return fail(s.error());
  auto scene = assets::loadScene(opt.scene);
  if (!scene) return fail(scene.error());
  printWarnings(scene->warnings);

  // Stop cleanly on SIGINT and SIGTERM: the loop ends, destructors restore
  // the CRTC and free every GL and window-system object, exit 0.
  gStop = 0;
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  auto display = Display::create(displayDescFor(opt, backend, *size));
  if (!display) return fail(display.error());
  Display& d = **display;
  const bool window = d.hasWindow();
  const int w = window ? d.windowWidth() : size->first;
  const int h = window ? d.windowHeight() : size->second;
  auto costs = profileOrDefault(opt.profile);
  if (!costs) return fail(costs.error());
  render::RendererDesc rd;
  rd.width = w;
  rd.height = h;
  rd.costs = *costs;
  auto renderer = render::Renderer::create(d, *scene, rd);
  if (!renderer) return fail(renderer.error());
  render::Renderer& r = **renderer;
  printWarnings(r.warnings());
  const double fps = opt.fps >= 0 ? opt.fps : (window ? 0 : 60);
  std::fprintf(stderr, "lucent kiosk: %s, %s, %dx%d%s, %s\n", backendName(backend),
               window ? d.outputName().c_str() : "offscreen", w, h,
               fps > 0 ? (", paced to " + std::to_string(int(fps)) + " fps").c_str()
                       : (window ? ", paced by swaps (vsync)" : ", unpaced"),
               opt.method.c_str());

  auto run = runLoop(opt, d, r, *method, w, h, fps);
  if (!run) return fail(run.error());
  if (GLenum e = glGetError(); e != GL_NO_ERROR) return fail(platformError(glErrorString(e) + " after the kiosk loop"));
  std::fprintf(stderr,
               "lucent kiosk: done (%s): %d frames in %.2f s, %.1f fps, frame %.2f ms (median) %.2f ms (p99), "
               "interval %.2f ms (median)%s\n",
               run->ended.c_str(), run->frames, run->seconds, run->seconds > 0 ? run->frames / run->seconds : 0,
               percentile(run->work, 0.5), percentile(run->work, 0.99), percentile(run->intervals, 0.5),
               shownText(d).c_str());
  if (!opt.screenshot.empty() && !run->shot.rgba.empty())
    if (Status s = assets::writePng(opt.screenshot, run->shot); !s) return fail(s.error());
  if (!opt.stats.empty())
    if (Status s = writeTextOutput(opt.stats, statsJson(opt, backend, d, r, *method, w, h, fps, *run)); !s)
      return fail(s.error());
  return 0;
}

}  // namespace lucent::tools
