#include "tools/lucent/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "assets/png.hpp"
#include "assets/profile_file.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "render/renderer.hpp"
#include "tools/lucent/common.hpp"

namespace lucent::tools {

namespace {

using render::Light;
using render::Method;
using render::Scene;

// A floor seen straight down, larger than the view: every pixel is one
// fragment of it. Lights 3 over it reach all of the view (kq 0.05).
Scene floorScene(int points, int spots, bool is_static) {
  Scene s;
  s.camera.position = {0, 10, 0};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 0, -1};
  s.ambient = {0.05, 0.05, 0.05};
  render::Material m;
  m.base_color = {0.5, 0.5, 0.5};
  s.materials.push_back(m);
  render::Surface floor;
  floor.quad = {{-50, 0, 50}, {100, 0, 0}, {0, 0, -100}};
  s.surfaces.push_back(floor);
  for (int i = 0; i < points + spots; ++i) {
    Light l;
    l.position = {-1.0 + 0.3 * i, 3, -0.5 + 0.2 * (i % 5)};
    l.color = {0.05, 0.05, 0.05};
    l.attenuation = {1, 0, 0.05};
    l.is_static = is_static;
    if (i >= points) {
      l.type = render::LightType::spot;
      l.direction = {0, -1, 0};
      l.cutoff_deg = 80;
      l.exponent = 1;
    }
    s.lights.push_back(l);
  }
  return s;
}

// n tiny quads (a few pixels each, apart), unlit: each a draw.
Scene tinyQuads(int n) {
  Scene s = floorScene(0, 0, false);
  s.surfaces.clear();
  const int side = 20;
  for (int i = 0; i < n; ++i) {
    render::Surface q;
    const double x = -8 + 16.0 * (i % side) / side, z = -4.5 + 9.0 * (i / side) / (n / side + 1);
    q.quad = {{x, 0, z}, {0.05, 0, 0}, {0, 0, -0.05}};
    s.surfaces.push_back(q);
  }
  return s;
}

// n lights just over the floor, each reaching a few pixels of it: with one
// light a pass, n passes each scissored to its footprint, as tiles' are.
Scene smallLights(int n) {
  Scene s = floorScene(0, 0, false);
  for (int i = 0; i < n; ++i) {
    Light l;
    l.position = {-8 + 16.0 * (i % 8) / 8, 0.05, -4 + 8.0 * (i / 8) / (n / 8 + 1)};
    l.color = {0.05, 0.05, 0.05};
    l.attenuation = {1, 0, 5000};
    s.lights.push_back(l);
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int runCalibrate(const CalibrateOptions& opt) {
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  if (Status s = assets::checkOutputPath(opt.output); !s) return fail(s.error());
  DisplayDesc dd;
  dd.width = size->first;
  dd.height = size->second;
  auto display = Display::create(dd);
  if (!display) return fail(display.error());
  render::RendererDesc desc;
  desc.width = size->first;
  desc.height = size->second;

  // The median frame time (ms) of `method` on `scene`, after two warm-ups;
  // `between` runs before each frame (an edit that forces a re-merge).
  Error error{ErrorKind::platform, ""};
  const auto time = [&](Scene& scene, Method method, const auto& between,
                        const render::RendererDesc& rd) -> double {
    auto r = render::Renderer::create(**display, scene, rd);
    if (!r) {
      error = r.error();
      return -1;
    }
    std::vector<double> t;
    for (int f = 0; f < opt.frames + 2; ++f) {
      between(scene, f);
      const auto t0 = std::chrono::steady_clock::now();
      if (Status st = (*r)->render(method, f); !st) {
        error = st.error();
        return -1;
      }
      glFinish();
      if (f >= 2) t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return median(t);
  };
  const auto none = [](Scene&, int) {};
  const auto timed = [&](Scene scene, Method method) { return time(scene, method, none, desc); };

  const double F = double(size->first) * size->second;  // every pixel, one fragment
  constexpr int kTiny = 300;
  Scene empty = tinyQuads(1);  // a draw of a few pixels: the frame itself
  const double t0 = timed(empty, Method::unlit);
  const double unlit = timed(floorScene(0, 0, false), Method::unlit);  // one base pass
  const double m1 = timed(floorScene(1, 0, false), Method::multi);
  const double m7 = timed(floorScene(7, 0, false), Method::multi);
  const double m14 = timed(floorScene(14, 0, false), Method::multi);
  const double p3 = timed(floorScene(3, 0, false), Method::multi);
  const double s3 = timed(floorScene(0, 3, false), Method::multi);
  const double r1 = timed(floorScene(1, 0, false), Method::reference);
  const double r3 = timed(floorScene(3, 0, false), Method::reference);
  // radial draws a plane as a curved piece: from tables, its passes unclipped.
  const double t1 = timed(floorScene(1, 0, false), Method::radial);
  const double t3 = timed(floorScene(3, 0, false), Method::radial);
  // accumulate adds each light in a pass of its own into the light buffer.
  const double a1 = timed(floorScene(1, 0, false), Method::accumulate);
  const double a7 = timed(floorScene(7, 0, false), Method::accumulate);
  const double tiny_unlit = timed(tinyQuads(kTiny), Method::unlit);
  // Passes of one light, scissored to a few pixels each, over the floor.
  constexpr int kSmall = 64;
  const double ambient = timed(floorScene(0, 0, false), Method::multi);
  double small_passes = 0;
  Scene small = smallLights(kSmall);
  const double small_lit = [&] {
    render::RendererDesc one = desc;
    one.lights_per_pass = 1;
    const double t = time(small, Method::multi, none, one);
    auto r = render::Renderer::create(**display, small, one);
    if (r && (*r)->render(Method::multi, 0)) small_passes = double((*r)->frameCounters().passes);
    return t;
  }();
  // A merge redone each frame (one light's colour toggles) against one
  // kept, over a floor merged at 1024 x 1024 (a budget that holds it).
  render::RendererDesc merging = desc;
  merging.merge_budget_bytes = std::size_t(64) << 20;
  Scene remerged = floorScene(4, 0, true), kept = floorScene(4, 0, true);
  const auto toggle = [](Scene& s, int f) { s.lights[0].color = glm::dvec3(f % 2 ? 0.05 : 0.04); };
  const double remerge = time(remerged, Method::merged, toggle, merging);
  const double merge_kept = time(kept, Method::merged, none, merging);
  if (!error.message.empty()) return fail(error);
  // The merge's texels, from the plan of a renderer like the timed one.
  double texels = 0;
  {
    auto r = render::Renderer::create(**display, kept, merging);
    if (!r) return fail(r.error());
    if (Status st = (*r)->render(Method::merged, 0); !st) return fail(st.error());
    for (const render::SurfacePlan& sp : (*r)->lastPlan()->surfaces)
      if (sp.kind == render::PassKind::merged) texels += double(sp.merged_width) * sp.merged_height;
  }
  if (texels == 0) return fail(platformError("calibrate: the merge it times was not made"));

  // Each cost from the difference of two frames that differ by it alone
  // (model/cost_profile.hpp says what each covers).
  render::CostProfile p;
  p.name = (*display)->caps().gl_renderer;
  const auto ns = [&](double ms, double per) { return std::max(ms * 1e6 / per, 0.0); };
  p.draw_us = std::max((tiny_unlit - t0) * 1e3 / (kTiny - 1), 0.0);
  // (Its passes less the base pass; each a draw.)
  p.pass_us = small_passes > 1 ? std::max((small_lit - ambient) * 1e3 / (small_passes - 1) - p.draw_us, 0.0) : 0.0;
  p.fragment_ns = ns(unlit - t0, F);
  p.fetch_ns = ns(m7 - m1, 6 * F);
  // 14 lights: a base pass of 7, then a blended pass of 7.
  p.blend_ns = std::max(ns(m14 - m7 - (p.pass_us + p.draw_us) * 1e-3, F) - 7 * p.fetch_ns, 0.0);
  p.dependent_fetch_ns = ns(s3 - p3, 3 * F);
  p.pixel_light_ns = ns(r3 - r1, 2 * F);
  p.pixel_fragment_ns = std::max(ns(r1 - t0, F) - p.fragment_ns - p.pixel_light_ns, 0.0);
  p.merge_texel_ns = ns(remerge - merge_kept, texels * 4);
  p.radial_light_ns = ns(t3 - t1, 2 * F);
  p.radial_fragment_ns = std::max(ns(t1 - t0, F) - p.fragment_ns - p.radial_light_ns, 0.0);
  p.buffer_light_ns = ns(a7 - a1 - 6 * (p.pass_us + p.draw_us) * 1e-3, 6 * F);
  if (Status st = assets::writeFileAtomic(opt.output, assets::profileJson(p)); !st) return fail(st.error());
  std::printf("calibrate: %s at %dx%d: pass %.1f us, draw %.1f us, fragment %.2f ns, blend %.2f ns, fetch %.2f ns, "
              "dependent fetch %.2f ns, per-pixel fragment %.2f ns, per-pixel light %.2f ns, merge texel %.2f ns, "
              "radial fragment %.2f ns, radial light %.2f ns, buffer light %.2f ns\n",
              p.name.c_str(), size->first, size->second, p.pass_us, p.draw_us, p.fragment_ns, p.blend_ns, p.fetch_ns,
              p.dependent_fetch_ns, p.pixel_fragment_ns, p.pixel_light_ns, p.merge_texel_ns, p.radial_fragment_ns,
              p.radial_light_ns, p.buffer_light_ns);
  return 0;
}

}  // namespace lucent::tools
