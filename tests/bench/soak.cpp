// The soak run: N frames (100 000 by default) of a scene with
// orbiting lights under `auto`, checking as it goes that resident memory and
// lucent's GL object count stay flat and no GL error is raised, and at the
// end that the last frame matches `reference` within the goal bounds
// (p99.9 <= 3, max <= 6). Prints one line per tenth and a summary (and, on
// a terminal, the frame it is at between them); exits 1
// when a check fails. ctest runs it briefly; the figures come from
//   build/bin/soak [--frames N] [--size WxH] [--method M] [SCENE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "gl/gl_object.hpp"
#include "lighting/image_metrics.hpp"
#include "tools/lucent/progress.hpp"
#include "render/renderer.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

// Resident set in KiB (/proc/self/statm), now.
long residentKiB() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// Peak resident set in KiB (VmHWM).
long peakKiB() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("MESA_GLES_VERSION_OVERRIDE", "2.0", 0);
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  long frames = 100000;
  Method method = Method::automatic;
  int width = 320, height = 192;
  std::string file = std::string(LUCENT_SOURCE_DIR) + "/tests/scenes/goal_room_orbit.json";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::strtol(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--size") && i + 1 < argc) std::sscanf(argv[++i], "%dx%d", &width, &height);
    else if (!std::strcmp(argv[i], "--method") && i + 1 < argc) {
      auto m = parseMethod(argv[++i]);
      if (!m) {
        std::fprintf(stderr, "soak: unknown method %s\n", argv[i]);
        return 2;
      }
      method = *m;
    }
    else file = argv[i];
  }
  if (frames < 10 || frames > 2000000000 || width < 1 || height < 1) {
    std::fprintf(stderr, "soak: usage: soak [--frames N, 10 to 2000000000] [--size WxH] [--method M] [SCENE]\n");
    return 2;
  }
  auto scene = assets::loadScene(file);
  if (!scene) {
    std::fprintf(stderr, "soak: %s\n", scene.error().message.c_str());
    return 3;
  }
  DisplayDesc dd;
  dd.width = width;
  dd.height = height;
  auto display = Display::create(dd);
  if (!display) {
    std::fprintf(stderr, "soak: %s\n", display.error().message.c_str());
    return 4;
  }
  RendererDesc rd;
  rd.width = width;
  rd.height = height;
  auto r = Renderer::create(**display, *scene, rd);
  if (!r) {
    std::fprintf(stderr, "soak: %s\n", r.error().message.c_str());
    return 4;
  }
  std::printf("soak: %s, %ld frames of %s at %dx%d on %s\n", file.c_str(), frames, methodName(method), width, height,
              (*display)->caps().gl_renderer.c_str());

  // The baseline after a warm-up tenth: every orbit position's maps made.
  const long warm = frames / 10;
  long rss_start = 0, rss_max = 0;
  std::int64_t names_start = 0;
  bool ok = true;
  const auto t0 = std::chrono::steady_clock::now();
  // "soak frames: N of M" on a terminal between the tenths' lines.
  lucent::tools::Progress progress("soak frames", int(frames));
  for (long f = 0; f < frames; ++f) {
    progress.at(int(f));
    if (Status s = (*r)->render(method, int(f)); !s) {
      std::fprintf(stderr, "soak: frame %ld: %s\n", f, s.error().message.c_str());
      return 1;
    }
    if (GLenum e = glGetError(); e != GL_NO_ERROR) {
      std::fprintf(stderr, "soak: frame %ld: GL error 0x%04x\n", f, e);
      ok = false;
    }
    if ((f + 1) % warm == 0) {
      progress.done();
      glFinish();
      const long rss = residentKiB();
      const std::int64_t names = gLiveGlNames.load();
      if (f + 1 == warm) rss_start = rss, names_start = names;
      rss_max = std::max(rss_max, rss);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("frame %7ld  %8.1f s  RSS %7ld KiB  GL names %lld\n", f + 1, s, rss, (long long)names);
      std::fflush(stdout);
      if (f + 1 > warm && names != names_start) {
        std::fprintf(stderr, "soak: GL names %lld, %lld after warm-up\n", (long long)names, (long long)names_start);
        ok = false;
      }
    }
  }
  glFinish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Image last = (*r)->readback();
  if (Status s = (*r)->render(Method::reference, int(frames - 1)); !s) return 1;
  const Image ref = (*r)->readback();
  std::vector<std::uint8_t> covered;
  (*r)->countFragments(&covered);
  const ImageError e = compareImages(last, ref, covered);
  const long rss_end = residentKiB();
  // Flat: within 4 MiB of the warmed-up figure (allocator and driver noise
  // are a few hundred KiB; a leak of a texture a frame is gigabytes).
  const bool flat = rss_max - rss_start <= 4096;
  std::printf("soak: %ld frames in %.1f s (%.3f ms a frame); RSS %ld KiB after warm-up, %ld at the end, "
              "at most %ld, peak (VmHWM) %ld; GL names %lld; last frame against reference: p99.9 %d, max %d\n",
              frames, seconds, 1000 * seconds / double(frames), rss_start, rss_end, rss_max, peakKiB(),
              (long long)names_start, e.p999, e.max);
  if (!flat) std::fprintf(stderr, "soak: resident memory grew by %ld KiB\n", rss_max - rss_start);
  if (e.p999 > 3 || e.max > 6) std::fprintf(stderr, "soak: the last frame is off the reference\n");
  return ok && flat && e.p999 <= 3 && e.max <= 6 ? 0 : 1;
}
