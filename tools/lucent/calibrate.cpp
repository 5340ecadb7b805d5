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

  // Each cost is the difference of two frames that differ by it alone:
  // (b's frame time - a's), ms, the median over frames timed in turns, a,
  // b, a, b, ... after two warm-ups each, and the median of three such
  // pairs of renderers. llvmpipe's frame times shift from run to run by
  // more than the differences: timed apart, one run after another, 64
  // small passes measured 4.0 to 4.5 us a pass in three runs of eight and
  // 24 to 32 in the others; frames timed side by side shift together, and
  // a pair that meets a slow state throughout is outvoted (3.7 to 4.2 us
  // in eight runs of eight: docs/planner.md, "Two drivers").
  Error error{ErrorKind::platform, ""};
  struct Side {
    Scene scene;
    Method method = Method::unlit;
    render::RendererDesc desc;
    bool toggle = false;  // one light's colour toggles each frame: the merge is redone
  };
  const auto side = [&](Scene scene, Method method) { return Side{std::move(scene), method, desc, false}; };
  const auto pairOnce = [&](Side& a, Side& b) -> double {
    auto x = render::Renderer::create(**display, a.scene, a.desc);
    auto y = render::Renderer::create(**display, b.scene, b.desc);
    if (!x || !y) {
      error = !x ? x.error() : y.error();
      return 0;
    }
    std::vector<double> d;
    for (int f = 0; f < opt.frames + 2; ++f) {
      double t[2] = {0, 0};
      for (int k = 0; k < 2; ++k) {
        Side& sd = k == 0 ? a : b;
        if (sd.toggle) sd.scene.lights[0].color = glm::dvec3(f % 2 ? 0.05 : 0.04);
        const auto t0 = std::chrono::steady_clock::now();
        if (Status st = (k == 0 ? *x : *y)->render(sd.method, f); !st) {
          error = st.error();
          return 0;
        }
        glFinish();
        t[k] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      }
      if (f >= 2) d.push_back(t[1] - t[0]);
    }
    return median(d);
  };
  const auto difference = [&](Side a, Side b) {
    std::vector<double> v;
    for (int k = 0; k < 3 && error.message.empty(); ++k) v.push_back(pairOnce(a, b));
    return median(v);
  };

  const double F = double(size->first) * size->second;  // every pixel, one fragment
  constexpr int kTiny = 300;
  const Side empty = side(tinyQuads(1), Method::unlit);  // a draw of a few pixels: the frame itself
  const auto floor = [&](int points, int spots, Method m) { return side(floorScene(points, spots, false), m); };
  const double unlit = difference(empty, floor(0, 0, Method::unlit));  // one base pass
  const double fetch7 = difference(floor(1, 0, Method::multi), floor(7, 0, Method::multi));
  const double pass7 = difference(floor(7, 0, Method::multi), floor(14, 0, Method::multi));
  const double spots3 = difference(floor(3, 0, Method::multi), floor(0, 3, Method::multi));
  const double r1 = difference(empty, floor(1, 0, Method::reference));
  const double pixel3 = difference(floor(1, 0, Method::reference), floor(3, 0, Method::reference));
  // radial draws a plane as a curved piece: from tables, its passes unclipped.
  const double t1 = difference(empty, floor(1, 0, Method::radial));
  const double radial3 = difference(floor(1, 0, Method::radial), floor(3, 0, Method::radial));
  // accumulate adds each light in a pass of its own into the light buffer.
  const double buffer7 = difference(floor(1, 0, Method::accumulate), floor(7, 0, Method::accumulate));
  const double draws = difference(empty, side(tinyQuads(kTiny), Method::unlit));
  // Passes of one light, scissored to a few pixels each, over the floor.
  constexpr int kSmall = 64;
  double small_passes = 0;
  Side small = side(smallLights(kSmall), Method::multi);
  small.desc.lights_per_pass = 1;
  const double small_over_ambient = difference(floor(0, 0, Method::multi), small);
  if (auto r = render::Renderer::create(**display, small.scene, small.desc); r && (*r)->render(Method::multi, 0))
    small_passes = double((*r)->frameCounters().passes);
  // A merge redone each frame (one light's colour toggles) against one
  // kept, over a floor merged at 1024 x 1024 (a budget that holds it).
  render::RendererDesc merging = desc;
  merging.merge_budget_bytes = std::size_t(64) << 20;
  Scene kept = floorScene(4, 0, true);
  const double remerge = difference(Side{kept, Method::merged, merging, false}, Side{kept, Method::merged, merging, true});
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

  // What each key covers: model/cost_profile.hpp.
  render::CostProfile p;
  p.name = (*display)->caps().gl_renderer;
  const auto ns = [&](double ms, double per) { return std::max(ms * 1e6 / per, 0.0); };
  p.draw_us = std::max(draws * 1e3 / (kTiny - 1), 0.0);
  // (Its passes less the base pass; each a draw.)
  p.pass_us = small_passes > 1 ? std::max(small_over_ambient * 1e3 / (small_passes - 1) - p.draw_us, 0.0) : 0.0;
  p.fragment_ns = ns(unlit, F);
  p.fetch_ns = ns(fetch7, 6 * F);
  // 14 lights: a base pass of 7, then a blended pass of 7.
  p.blend_ns = std::max(ns(pass7 - (p.pass_us + p.draw_us) * 1e-3, F) - 7 * p.fetch_ns, 0.0);
  p.dependent_fetch_ns = ns(spots3, 3 * F);
  p.pixel_light_ns = ns(pixel3, 2 * F);
  p.pixel_fragment_ns = std::max(ns(r1, F) - p.fragment_ns - p.pixel_light_ns, 0.0);
  p.merge_texel_ns = ns(remerge, texels * 4);
  p.radial_light_ns = ns(radial3, 2 * F);
  p.radial_fragment_ns = std::max(ns(t1, F) - p.fragment_ns - p.radial_light_ns, 0.0);
  p.buffer_light_ns = ns(buffer7 - 6 * (p.pass_us + p.draw_us) * 1e-3, 6 * F);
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
