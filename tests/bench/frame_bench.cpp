// Frame times of the goal scenes, method against method in one run
// (llvmpipe, 800x480). Compare the ratios it prints; absolute times drift.
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "render/renderer.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

Display& display() {
  static std::unique_ptr<Display> d = [] {
    DisplayDesc desc;
    desc.width = 800;
    desc.height = 480;
    auto r = Display::create(desc);
    if (!r) std::abort();
    return std::move(r.value());
  }();
  return *d;
}

const Scene& scene(const std::string& name) {
  static std::map<std::string, Scene> scenes;
  auto it = scenes.find(name);
  if (it == scenes.end()) {
    auto s = assets::loadScene(std::string(LUCENT_SOURCE_DIR) + "/tests/scenes/" + name + ".json");
    if (!s) std::abort();
    it = scenes.emplace(name, std::move(s.value())).first;
  }
  return it->second;
}

void BM_Frame(benchmark::State& state, const char* name, Method method, bool merged_f16 = true) {
  RendererDesc d;
  d.merged_f16 = merged_f16;
  d.width = 800;
  d.height = 480;
  auto r = Renderer::create(display(), scene(name), d);
  if (!r) {
    state.SkipWithError(r.error().message.c_str());
    return;
  }
  int frame = 0;
  for (int i = 0; i < 2; ++i) {  // warm-up: shader JIT, maps, the first merge
    (void)(*r)->render(method, frame++);
    glFinish();
  }
  for (auto _ : state) {
    if (!(*r)->render(method, frame++)) state.SkipWithError("render failed");
    glFinish();
  }
}

#define LUCENT_FRAME(scene_name, m)                                                           \
  BENCHMARK_CAPTURE(BM_Frame, scene_name##_##m, #scene_name, Method::m)->Unit(benchmark::kMillisecond)

LUCENT_FRAME(goal_floor_32, reference);
LUCENT_FRAME(goal_floor_32, automatic);
LUCENT_FRAME(goal_floor_32, multi);
LUCENT_FRAME(goal_floor_32, accumulate);
LUCENT_FRAME(goal_room_static, unlit);
LUCENT_FRAME(goal_room_static, merged);
BENCHMARK_CAPTURE(BM_Frame, goal_room_static_merged_rgba8, "goal_room_static", Method::merged, false)
    ->Unit(benchmark::kMillisecond);
LUCENT_FRAME(goal_room_static, reference);
LUCENT_FRAME(goal_room_orbit, reference);
LUCENT_FRAME(goal_room_orbit, automatic);

}  // namespace

int main(int argc, char** argv) {
  // The same pinned driver as the tests: llvmpipe, GLES 2.0.
  setenv("MESA_GLES_VERSION_OVERRIDE", "2.0", 0);
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
