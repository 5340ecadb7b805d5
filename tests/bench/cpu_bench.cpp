// The CPU parts (docs/architecture.md: light-map math, the planner, scene files): scene parsing, light-map
// generation, texgen setup per (surface, light), and the planner per frame
// at 10 to 10000 surfaces x 1 to 1000 lights, so that its growth shows
// (planner issue goal: 1000 surfaces x 64 lights <= 1 ms).
#include <chrono>
#include <string>

#include <benchmark/benchmark.h>

#include "assets/scene_file.hpp"
#include "lighting/light_math.hpp"
#include "lighting/texgen.hpp"

#include "lighting/planner.hpp"

namespace {

using namespace lucent::render;

Scene grid(int surfaces, int lights, bool all_in_view = false) {
  // Floor tiles in a square grid, lights orbiting above them. The default
  // camera sees about a sixth of a 1000-tile grid (the planner plans no
  // lights for the others: docs/planner.md, "Surfaces out of view");
  // all_in_view looks down on the whole of it.
  Scene s;
  s.materials.push_back(Material{});
  const int side = 1;
  int n = 1;
  while (n * n < surfaces) ++n;
  for (int i = 0; i < surfaces; ++i) {
    Surface q;
    q.quad = {{double(i % n) * side, 0, -double(i / n) * side}, {side, 0, 0}, {0, 0, -side}};
    s.surfaces.push_back(q);
  }
  if (all_in_view) {
    s.camera.position = {n / 2.0, 1.2 * n, -n / 2.0};
    s.camera.target = {n / 2.0, 0, -n / 2.0};
    s.camera.up = {0, 0, -1};
    s.camera.far = 2.0 * n;
  }
  unsigned state = 7;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24);
  };
  for (int i = 0; i < lights; ++i) {
    Light l;
    l.color = {0.05, 0.05, 0.05};
    l.attenuation = {0, 0, 1};
    l.orbit.enabled = true;
    l.orbit.center = {next() * n, 0.5 + next(), -next() * n};
    l.orbit.radius = 1;
    l.orbit.period_frames = 100 + i;
    s.lights.push_back(l);
  }
  return s;
}

// A planner's first frame fits every light's map once (the map memo), and
// google-benchmark makes a new planner for each batch it tries: timed in
// the loop, that would count a share of it against the per-frame time,
// more the fewer the iterations. So the first frames run before the loop,
// and the first's time is a counter of its own (ms).
double firstFramesMs(Planner& planner, int& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(planner.update(frame++).totals.passes);
  const double first = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (int i = 0; i < 2; ++i) benchmark::DoNotOptimize(planner.update(frame++).totals.passes);
  return first;
}

void BM_Plan(benchmark::State& state, bool all_in_view) {
  const Scene s = grid(int(state.range(0)), int(state.range(1)), all_in_view);
  PlanDesc d;
  Planner planner(s, d);
  int frame = 0;
  state.counters["first_frame_ms"] = firstFramesMs(planner, frame);
  for (auto _ : state) benchmark::DoNotOptimize(planner.update(frame++).totals.passes);
  state.counters["pairs"] = double(state.range(0) * state.range(1));
  // The pairs that reach (what the planner's per-pair phases work on).
  double reaching = 0;
  for (const SurfacePlan& sp : planner.plan().surfaces) reaching += sp.reaching;
  state.counters["reaching"] = reaching;
  state.counters["passes"] = planner.plan().totals.passes;
  // The surfaces the planner plans lights for.
  const CameraMatrices m = cameraMatrices(s.camera, lucent::kDefaultWidth, lucent::kDefaultHeight);
  double in_view = 0;
  for (const Surface& q : s.surfaces) in_view += !quadOutsideView(m, q.quad);
  state.counters["in_view"] = in_view;
}
void BM_Plan(benchmark::State& state) { BM_Plan(state, false); }
void BM_PlanInView(benchmark::State& state) { BM_Plan(state, true); }
BENCHMARK(BM_Plan)->Args({1000, 64})->Args({100, 64})->Args({1, 20000})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanInView)->Args({1000, 64})->Args({100, 64})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan)
    ->ArgsProduct({{10, 100, 1000, 10000}, {1, 10, 100, 1000}})
    ->Unit(benchmark::kMicrosecond);

Scene tiledFloor(int lights) {
  // A 20 x 20 floor seen at an angle, small lights orbiting just over it
  // (each reaching about 0.5 of it): its planning is mostly tiles'.
  Scene s;
  s.camera.position = {0, 14, 14};
  s.camera.target = {0, 0, 0};
  s.materials.push_back(Material{});
  Surface floor;
  floor.quad = {{-10, 0, 10}, {20, 0, 0}, {0, 0, -20}};
  s.surfaces.push_back(floor);
  unsigned state = 11;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24);
  };
  for (int i = 0; i < lights; ++i) {
    Light l;
    l.color = {0.03, 0.03, 0.03};
    l.attenuation = {1, 0, 600};
    l.orbit.enabled = true;
    l.orbit.center = {-9.5 + 19 * next(), 0.1 + 0.5 * next(), -9.5 + 19 * next()};
    l.orbit.radius = 0.3;
    l.orbit.period_frames = 100 + i % 50;
    s.lights.push_back(l);
  }
  return s;
}

// The tile planning of 2000 and 20 000 lights (issue goal: <= 5 ms for 20 000).
void BM_PlanTiles(benchmark::State& state) {
  const Scene s = tiledFloor(int(state.range(0)));
  Planner planner(s, PlanDesc{});
  int frame = 0;
  state.counters["first_frame_ms"] = firstFramesMs(planner, frame);
  for (auto _ : state) benchmark::DoNotOptimize(planner.update(frame++).totals.passes);
  state.counters["tiles"] = planner.plan().totals.tiles;
  state.counters["passes"] = planner.plan().totals.passes;
  state.counters["faded"] = planner.plan().totals.faded;
}
BENCHMARK(BM_PlanTiles)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

// Lights past white whose left-overs the estimate sums where they fall
// (docs/accuracy.md, "The estimate"): corpus seed 5006's floor and its two
// bright lights, orbiting, so that the sum is made again every frame;
// range(0) 0 leaves them still (its memo answers).
void BM_PlanLeftOversMeet(benchmark::State& state) {
  Scene s;
  s.camera.position = {2.661888, 3.113728, 2.494147};
  s.camera.target = {-0.7629247, 0.2371692, -0.8728244};
  s.camera.fov_y_deg = 73.02225;
  Material m;
  m.base_color = {0.8100461, 0.5015463, 0.6308972};
  s.materials.push_back(m);
  Surface floor;
  floor.quad = {{-3.265, 0, 3.265}, {6.53, 0, 0}, {0, 0, -6.53}};
  s.surfaces.push_back(floor);
  Light a, b;
  a.color = {1037.049, 1968.83, 1186.318};
  a.attenuation = {0.009953293, 2.675588, 19.49228};
  a.position = {1.790948, 1.424292, -0.173094};
  b.color = {94.35781, 94.35781, 94.35781};
  b.attenuation = {0.05439738, 4.494278, 15.5844};
  b.position = {-1.734072, 0.4509139, 0.1483497};
  for (Light* l : {&a, &b})
    if (state.range(0)) l->orbit = {true, l->position, 0.2, {0, 1, 0}, 97};
  s.lights = {a, b};
  Planner planner(s, PlanDesc{});
  int frame = 0;
  state.counters["first_frame_ms"] = firstFramesMs(planner, frame);
  for (auto _ : state) benchmark::DoNotOptimize(planner.update(frame++).totals.passes);
  state.counters["estimate"] = planner.plan().surfaces[0].estimated_error;
  state.counters["per_pixel"] = planner.plan().surfaces[0].kind == PassKind::pixel;
}
BENCHMARK(BM_PlanLeftOversMeet)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ParseScene(benchmark::State& state) {
  const std::string file = std::string(LUCENT_SOURCE_DIR) + "/assets/scenes/demo.json";
  for (auto _ : state) {
    auto s = lucent::assets::loadScene(file);
    if (!s) state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ParseScene)->Unit(benchmark::kMicrosecond);

// Loading real assets into scene surfaces: decode, place, planar detection
// and the evaluator's BVH (what a scene file's mesh or gltf entry costs).
void BM_LoadAsset(benchmark::State& state, const char* file) {
  const std::string dir = std::string(LUCENT_SOURCE_DIR) + "/../shared/data/draco/";
  const bool gltf = std::string(file).find(".glb") != std::string::npos;
  const std::string text = std::string(R"({"version": 1, "surfaces": [{")") + (gltf ? "gltf" : "mesh") +
                           "\": \"" + dir + file + "\"}]}";
  std::size_t surfaces = 0;
  for (auto _ : state) {
    auto s = lucent::assets::parseScene(text, dir + "bench.json");
    if (!s) {
      state.SkipWithError(s.error().message.c_str());
      break;
    }
    surfaces = s->surfaces.size();
    benchmark::DoNotOptimize(s);
  }
  state.counters["surfaces"] = double(surfaces);
}
BENCHMARK_CAPTURE(BM_LoadAsset, duck_glb, "Duck.glb")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadAsset, bunny_drc, "bunny_gltf.drc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadAsset, box_draco_glb, "Box_Draco.glb")->Unit(benchmark::kMillisecond);

void BM_GenerateLightMap(benchmark::State& state) {
  const int size = int(state.range(0));
  const Mix mix = mixFor({0.3, 0.1, 0.2}, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(generateLightMap(mix, 8.0, size));
  state.counters["texels"] = double(size) * size;
}
BENCHMARK(BM_GenerateLightMap)->Arg(16)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMicrosecond);

// Per (surface, light) and frame: placement, the lattice fit, the texgen.
void BM_TexgenSetup(benchmark::State& state) {
  const Scene s = grid(64, 64);
  std::vector<SurfaceFrame> frames;
  for (const Surface& q : s.surfaces) frames.push_back(surfaceFrame(q.quad));
  constexpr int kSteps = 16;
  int frame = 0;
  for (auto _ : state) {
    for (size_t l = 0; l < s.lights.size(); ++l) {
      const glm::dvec3 pos = lightPositionAt(s.lights[l], frame);
      for (size_t i = 0; i < s.surfaces.size(); ++i) {
        const LightOnSurface p = placeLight(s.surfaces[i], frames[i], s.lights[l], pos);
        if (!p.lit) continue;
        const Mix lattice = latticeMix(nearestLatticePoint(p.mix, kSteps), kSteps);
        benchmark::DoNotOptimize(lightTexgen(frames[i], p, 8.0 / latticeFit(p.mix, lattice, p.needed_u)));
      }
    }
    ++frame;
  }
  state.counters["pairs"] = benchmark::Counter(double(s.surfaces.size() * s.lights.size()),
                                               benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TexgenSetup)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
