// The planner's CPU cost per frame (DESIGN section 6; issue goal: 1000
// surfaces x 64 lights <= 1 ms).
#include <benchmark/benchmark.h>

#include "render/planner.hpp"

namespace {

using namespace lucent::render;

Scene grid(int surfaces, int lights) {
  // Floor tiles in a square grid, lights orbiting above them.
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

void BM_Plan(benchmark::State& state) {
  const Scene s = grid(int(state.range(0)), int(state.range(1)));
  PlanDesc d;
  Planner planner(s, d);
  int frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(planner.update(frame++).totals.passes);
  state.counters["pairs"] = double(state.range(0) * state.range(1));
}
BENCHMARK(BM_Plan)->Args({1000, 64})->Args({100, 64})->Args({1, 20000})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
