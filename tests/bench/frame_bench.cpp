// Frame times of tests/scenes' goal scenes, method against method in one run
// (llvmpipe, 800x480). Compare the ratios it prints; absolute times drift.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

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

// The goals as ratios: frames of `method` and of `baseline` alternate
// one by one in the same run, each timed to glFinish, so that a noisy
// machine slows both alike. The counters are the two medians and their ratio.
void BM_Ratio(benchmark::State& state, const char* name, Method method, Method baseline) {
  RendererDesc d;
  d.width = 800;
  d.height = 480;

  auto a = Renderer::create(display(), scene(name), d);
  auto b = Renderer::create(display(), scene(name), d);
  if (!a || !b) {
    state.SkipWithError("cannot create the renderers");
    return;
  }
  int frame = 0;
  const auto timed = [&](Renderer& r, Method m) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = bool(r.render(m, frame));
    glFinish();
    if (!ok) state.SkipWithError("render failed");
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < 3; ++i, ++frame) {  // warm-up: shader JIT, maps, the first merge
    timed(**a, method);
    timed(**b, baseline);
  }
  std::vector<double> ta, tb;
  for (auto _ : state) {
    ta.push_back(timed(**a, method));
    tb.push_back(timed(**b, baseline));
    ++frame;
  }
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double ma = median(ta), mb = median(tb);
  state.counters["method_ms"] = ma;
  state.counters["baseline_ms"] = mb;
  state.counters["ratio"] = ma / mb;
}

#define LUCENT_RATIO(scene_name, m, base)                                                                   \
  BENCHMARK_CAPTURE(BM_Ratio, scene_name##_##m##_over_##base, #scene_name, Method::m, Method::base) \
      ->Unit(benchmark::kMillisecond)

// The goals of the planner issue: auto / reference <= 0.5 on the floor of 32
// moving lights, merged / unlit <= 1.3 in the static room, auto / reference
// <= 0.7 with the room's lights orbiting.
LUCENT_RATIO(goal_floor_32, automatic, reference);
LUCENT_RATIO(goal_room_static, merged, unlit);
LUCENT_RATIO(goal_room_orbit, automatic, reference);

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
