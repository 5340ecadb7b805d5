// The lucent command: render, view, plan, bench, calibrate, kiosk and info (docs/command-line.md).
// Exit codes: 0 done, 1 render --fail-above past its bound, 2 bad usage, 3 bad input, 4 platform
// or GL failure.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "assets/png.hpp"
#include "assets/profile_file.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "platform/environment.hpp"
#include "platform/gl.hpp"
#include "platform/gl_alloc.hpp"
#include "tools/lucent/frame_stats.hpp"
#include "lighting/image_metrics.hpp"
#include "lighting/method.hpp"
#include "render/renderer.hpp"
#include "tools/lucent/bench.hpp"
#include "tools/lucent/calibrate.hpp"
#include "tools/lucent/common.hpp"
#include "tools/lucent/kiosk.hpp"
#include "tools/lucent/stability.hpp"
#include "tools/lucent/usage.hpp"
#include "tools/lucent/view.hpp"
#include "tools/lucent/corpus_sweep.hpp"

namespace {

using namespace lucent;

const std::string kMethods = render::methodNames();

using tools::fail;
using tools::parseSize;
using tools::printWarnings;

struct RenderOptions {
  std::string scene;
  std::string output;
  std::string method = "auto";
  std::string size = defaultSizeText();
  int map_size = 0;  // by format: 128 for f16, 256 for l8
  double map_budget_kib = double(render::LightMapDesc::kDefaultBudget) / 1024;
  std::string map_format = "auto";
  int tessellate = render::RendererDesc::kDefaultTessellation;
  int budget = render::kDefaultBudget;
  double merge_budget_mib = double(render::kDefaultMergeBudgetBytes) / (1 << 20);
  bool no_clip = false;
  double error_target = 3;
  int frames = 1;
  std::string stats;
  std::string lambert = "fragment";
  int cookie_size = 0, table_size = 0, volume_size = 0;  // 0: ShapeDesc's defaults
  bool no_volumes = false;
  bool no_batches = false;
  bool no_white = false;
  bool no_split = false;
  std::string profile;  // a cost profile (lucent calibrate); empty: llvmpipe's built in
  bool compare = false;  // the last frame against the reference
  std::string diff;      // its heat map (PNG); implies compare
  int fail_above = -1;   // exit 1 where p99.9 is above this; implies compare
};

struct PlanOptions {
  std::string scene;
  std::string method = "auto";
  std::string size = defaultSizeText();
  int budget = render::kDefaultBudget;
  double merge_budget_mib = double(render::kDefaultMergeBudgetBytes) / (1 << 20);
  double error_target = 3;
  int frame = 0;
  bool volumes = false;
  bool batches = false;
  bool no_split = false;
  std::string profile;
  std::string output = "-";  // the plan's JSON; -: standard output
};

// A warning for each option given that the method does not read: it would
// change nothing, and say nothing.
void warnUnused(const CLI::App& sub, render::Method m, const render::Scene& scene) {
  using render::Method;
  const auto in = [m](std::initializer_list<Method> ms) { return std::find(ms.begin(), ms.end(), m) != ms.end(); };
  const bool planned = render::isPlanned(m);
  const bool maps = in({Method::modulate, Method::accumulate, Method::multi, Method::merged, Method::automatic});
  // Radial and volume passes: every surface under radial and volume, curved
  // pieces under the other planned methods.
  const bool curved = std::any_of(scene.surfaces.begin(), scene.surfaces.end(), [](const render::Surface& q) { return !q.planar; });
  const bool shapes = in({Method::radial, Method::volume}) || (planned && curved);
  const char* const kMaps = "modulate, accumulate, multi, merged and auto";
  const char* const kShapes = "radial and volume, and the planned methods' curved pieces";
  const char* const kPlanned = "the planned methods: multi, merged, radial, volume and auto";
  struct Rule {
    const char* option;
    bool applies;
    const char* where;
  };
  const Rule rules[] = {
      {"--map-size", maps, kMaps},       {"--map-budget", maps, kMaps},
      {"--map-format", maps, kMaps},     {"--cookie-size", maps, kMaps},
      {"--tessellate", m == Method::vertex, "vertex"},
      {"--lambert", shapes, kShapes},    {"--table-size", shapes, kShapes},
      {"--volume-size", shapes, kShapes}, {"--no-volumes", shapes, kShapes},
      {"--budget", planned, kPlanned},   {"--profile", planned, kPlanned},
      {"--merge-budget", in({Method::merged, Method::automatic}), "merged and auto"},
      {"--error-target", m == Method::automatic, "auto"},
      {"--no-batches", m == Method::automatic, "auto"},
      {"--no-white", m == Method::automatic, "auto"},
      {"--no-split", m == Method::automatic, "auto"},
      {"--no-clip", maps || planned, "modulate, accumulate and the planned methods"},
  };
  for (const Rule& r : rules)
    if (!r.applies && sub.get_option(r.option)->count() > 0)
      std::fprintf(stderr, "lucent: warning: %s does nothing with %s%s (it applies to %s)\n", r.option,
                   render::methodName(m), r.where == kShapes && planned ? " in a scene without curved pieces" : "",
                   r.where);
}

// kiosk's: the options of other platforms, and --profile where nothing is planned.
void warnUnusedKiosk(const CLI::App& sub, const tools::KioskOptions& ko) {
  const std::string& p = ko.platform;
  const bool windowed = p == "x11" || p == "wayland";
  struct Rule {
    const char* option;
    bool applies;
    const char* where;
  };
  const auto method = render::parseMethod(ko.method);
  const Rule rules[] = {
      {"--device", p == "kms", "kms"},
      {"--connector", p == "kms", "kms"},
      {"--mode", p == "kms", "kms"},
      {"--fullscreen", windowed, "x11 and wayland"},
      {"--swap-interval", windowed, "x11 and wayland"},
      {"--size", p != "kms", "surfaceless, x11 and wayland (kms takes --mode)"},
  };
  for (const Rule& r : rules)
    if (!r.applies && sub.get_option(r.option)->count() > 0)
      std::fprintf(stderr, "lucent: warning: %s does nothing on %s (it applies to %s)\n", r.option, p.c_str(), r.where);
  if (method && !render::isPlanned(*method) && sub.get_option("--profile")->count() > 0)
    std::fprintf(stderr, "lucent: warning: --profile does nothing with %s (it applies to the planned methods)\n",
                 ko.method.c_str());
}

int runRender(const RenderOptions& opt, CLI::App& sub) {
  auto method = render::parseMethod(opt.method);
  if (!method) {
    return fail(usageError("--method: " + tools::unknownWord("method", opt.method, tools::methodWords()) +
                           tools::seeHelp(sub.get_name())));
  }
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  // Before any work: an output that cannot be written is bad usage.
  if (Status s = assets::checkOutputPath(opt.output); !s) return fail(s.error());
  if (!opt.diff.empty())
    if (Status s = assets::checkOutputPath(opt.diff); !s) return fail(s.error());
  if (!opt.stats.empty())
    if (Status s = tools::checkTextOutput(opt.stats); !s) return fail(s.error());

  auto scene = assets::loadScene(opt.scene);
  if (!scene) return fail(scene.error());
  printWarnings(scene->warnings);
  warnUnused(sub, *method, *scene);
  auto costs = tools::profileOrDefault(opt.profile);
  if (!costs) return fail(costs.error());

  DisplayDesc desc;
  desc.width = size->first;
  desc.height = size->second;
  auto display = Display::create(desc);
  if (!display) return fail(display.error());
  render::RendererDesc rdesc;
  rdesc.width = size->first;
  rdesc.height = size->second;
  rdesc.maps.size = opt.map_size;
  rdesc.maps.format = *render::parseMapFormat(opt.map_format);
  rdesc.maps.budget = std::size_t(opt.map_budget_kib * 1024);
  rdesc.tessellate = opt.tessellate;
  rdesc.budget = opt.budget;
  rdesc.merge_budget_bytes = std::size_t(opt.merge_budget_mib * (1 << 20));
  rdesc.clip = !opt.no_clip;
  rdesc.error_target = opt.error_target;
  rdesc.lambert_per_vertex = opt.lambert == "vertex";
  rdesc.shapes.cookie_size = opt.cookie_size;
  rdesc.shapes.table_size = opt.table_size;
  rdesc.shapes.volume_size = opt.volume_size;
  rdesc.volumes = !opt.no_volumes;
  rdesc.batches = !opt.no_batches;
  rdesc.white = !opt.no_white;
  rdesc.split = !opt.no_split;
  rdesc.costs = *costs;
  auto renderer = render::Renderer::create(**display, *scene, rdesc);
  if (!renderer) return fail(renderer.error());
  render::Renderer& r = **renderer;
  printWarnings(r.warnings());
  // Fallbacks taken while rendering (out of GPU memory) warn as they happen.
  size_t warned = r.warnings().size();
  auto warnNew = [&] {
    printWarnings({r.warnings().begin() + std::ptrdiff_t(warned), r.warnings().end()});
    warned = r.warnings().size();
  };
  if (*method == render::Method::reference && !r.referenceHighp())
    std::fprintf(stderr,
                 "lucent: warning: this device has no fragment highp; reference runs in mediump "
                 "and its accuracy is reduced\n");

  std::vector<double> times;
  times.reserve(static_cast<size_t>(opt.frames));
  // Progress, on a terminal only, for runs long enough to wonder about.
  tools::Progress progress("render", opt.frames);
  for (int f = 0; f < opt.frames; ++f) {
    progress.at(f);
    const auto t0 = std::chrono::steady_clock::now();
    Status s = r.render(*method, f);
    if (!s && r.contextLost()) {
      // A GPU reset: a new context, everything rebuilt, the frame again.
      std::fprintf(stderr, "lucent: warning: %s; rebuilding\n", s.error().message.c_str());
      if (Status rc = (*display)->recreateContext(); !rc) return fail(rc.error());
      if (Status rb = r.rebuild(); !rb) return fail(rb.error());
      warned = r.warnings().size();  // create-time notes, printed once already
      s = r.render(*method, f);
    }
    if (!s) return fail(s.error());
    warnNew();
    glFinish();
    const auto t1 = std::chrono::steady_clock::now();
    // The first frame pays for shader JIT and uploads; it is left out.
    if (f > 0 || opt.frames == 1)
      times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }

  render::FrameStats st;
  st.method = opt.method;
  st.rendered_method = render::methodName(*method);
  st.width = size->first;
  st.height = size->second;
  st.frames = opt.frames;
  st.timed_frames = static_cast<int>(times.size());
  st.frame_ms = render::summarizeFrameTimes(times);
  const render::DrawCounters& c = r.frameCounters();
  st.passes = c.passes;
  st.draw_calls = c.draw_calls;
  st.program_changes = c.program_changes;
  st.texture_binds = c.texture_binds;
  st.state_changes = c.state_changes;
  st.texture_bytes = r.textureBytes();
  const bool usesMaps = render::usesLightMaps(*method);
  st.light_map_bytes = usesMaps ? r.lightMapBytes() : 0;
  st.light_maps = usesMaps && r.lightMaps() ? r.lightMaps()->count() : 0;
  st.map_size = usesMaps && r.lightMaps() ? r.lightMaps()->size() : 0;
  st.map_format = usesMaps && r.lightMaps() ? render::mapFormatName(r.lightMaps()->format()) : "";
  st.fallback_passes = r.fallbackPasses();
  st.target_bytes = r.targetBytes();
  st.buffer_bytes = r.bufferBytes();
  st.gl_renderer = (*display)->caps().gl_renderer;
  st.profile = rdesc.costs.name;
  st.gl_version = (*display)->caps().gl_version;
  st.target = r.target().usesPbuffer() ? "pbuffer" : "fbo";
  st.fragment_highp = r.referenceHighp();
  st.precision = r.referenceHighp() ? "highp" : "mediump (reduced accuracy)";
  if (const render::Plan* plan = r.lastPlan()) {
    st.budget = plan->budget;
    st.lights_per_pass = plan->lights_per_pass;
    st.merges = r.mergesLastFrame();
    st.merged_bytes = r.mergedBytes();
    st.faded = plan->totals.faded;
    st.batched = plan->totals.batched;
    st.saturated = plan->totals.saturated;
    st.error_bound = plan->totals.max_error_bound;
  }
  st.surfaces = render::countSurfaces(*scene);

  render::Image image = r.readback();
  st.fragments_shaded = r.countFragments();
  st.texel_fetches = r.texelFetches();
  // --compare: the reference at the same frame, on the same renderer, over
  // the pixels the scene covers (as lucent bench measures).
  const bool compare = opt.compare || !opt.diff.empty() || opt.fail_above >= 0;
  render::ImageError err;
  render::Image heat;
  if (compare) {
    auto want = tools::renderReference(r, opt.frames - 1);
    if (!want) return fail(want.error());
    err = render::compareImages(image, want->image, want->covered);
    if (!opt.diff.empty()) heat = render::differenceHeatMap(image, want->image, want->covered);
  }
  if (GLenum e = glGetError(); e != GL_NO_ERROR)
    return fail(platformError(glErrorString(e) + " after rendering"));

  progress.done();
  if (Status s = assets::writePng(opt.output, image); !s) return fail(s.error());
  if (!opt.diff.empty())
    if (Status s = assets::writePng(opt.diff, heat); !s) return fail(s.error());
  if (!opt.stats.empty())
    if (Status s = tools::writeTextOutput(opt.stats, render::toJson(st)); !s) return fail(s.error());
  // What ran, on one line (stderr: stdout may be the stats).
  std::fprintf(stderr, "lucent: %s, %dx%d, %d frame%s, %.2f ms a frame (median), %llu passes: %s\n",
               st.rendered_method.c_str(), st.width, st.height, st.frames, st.frames == 1 ? "" : "s",
               st.frame_ms.median, static_cast<unsigned long long>(st.passes), opt.output.c_str());
  if (compare) {
    char psnr[32];
    if (std::isfinite(err.psnr))
      std::snprintf(psnr, sizeof psnr, "%.1f dB", err.psnr);
    else
      std::snprintf(psnr, sizeof psnr, "inf (identical)");
    std::fprintf(stderr, "lucent: against reference: max %d, p99.9 %d, RMSE %.3f, PSNR %s over %llu pixels%s%s\n",
                 err.max, err.p999, err.rmse, psnr, static_cast<unsigned long long>(err.pixels),
                 opt.diff.empty() ? "" : "; difference: ", opt.diff.c_str());
    if (!r.referenceHighp())
      std::fprintf(stderr, "lucent: warning: the reference ran in mediump (no fragment highp): the comparison is coarser\n");
    if (opt.fail_above >= 0 && err.p999 > opt.fail_above) {
      std::fprintf(stderr, "lucent: p99.9 %d is above --fail-above %d\n", err.p999, opt.fail_above);
      return 1;
    }
  }
  return 0;
}

int runPlan(const PlanOptions& opt) {
  auto method = render::parseMethod(opt.method);
  if (!method || !render::isPlanned(*method)) {
    std::vector<std::string> planned;
    for (const render::MethodInfo& m : render::methods())
      if (m.planned) planned.push_back(m.name);
    std::string names;
    for (size_t i = 0; i < planned.size(); ++i)
      names += (i == 0 ? "" : i + 1 == planned.size() ? " and " : ", ") + planned[i];
    return fail(usageError("--method: plans exist for " + names + ", not '" + opt.method + "'"));
  }
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  if (Status s = tools::checkTextOutput(opt.output); !s) return fail(s.error());
  auto scene = assets::loadScene(opt.scene);
  if (!scene) return fail(scene.error());
  printWarnings(scene->warnings);
  render::PlanDesc d;
  d.method = *method;
  d.budget = opt.budget;
  d.width = size->first;
  d.height = size->second;
  d.merge_budget_bytes = std::size_t(opt.merge_budget_mib * (1 << 20));
  d.error_target = opt.error_target;
  d.volumes = opt.volumes;
  d.batches = opt.batches;
  d.split = !opt.no_split;
  auto costs = tools::profileOrDefault(opt.profile);
  if (!costs) return fail(costs.error());
  d.costs = *costs;
  render::Planner planner(*scene, d);
  if (Status s = tools::writeTextOutput(opt.output, render::planToJson(planner.update(opt.frame), &*scene)); !s)
    return fail(s.error());
  return 0;
}

int runInfo() {
  auto display = Display::create();
  if (!display) return fail(display.error());
  const Display& d = **display;
  const Caps& c = d.caps();
  const Limits& l = c.limits;
  const Limits& m = kGles2Minimums;
  std::printf("EGL platform: %s\n", d.egl().platform.c_str());
  std::string backends;
  for (Backend b : {Backend::surfaceless, Backend::x11, Backend::wayland, Backend::kms})
    if (backendBuilt(b)) backends += std::string(backends.empty() ? "" : ", ") + backendName(b);
  std::printf("display backends built: %s\n", backends.c_str());
  std::printf("EGL vendor: %s\nEGL version: %s\nEGL client APIs: %s\n", d.egl().vendor.c_str(),
              d.egl().version.c_str(), d.egl().client_apis.c_str());
  std::printf("GL_VENDOR: %s\nGL_RENDERER: %s\nGL_VERSION: %s\nGL_SHADING_LANGUAGE_VERSION: %s\n",
              c.gl_vendor.c_str(), c.gl_renderer.c_str(), c.gl_version.c_str(), c.glsl_version.c_str());
  std::printf("limits (this device / GLES 2.0 minimum)%s:\n",
              c.minimums ? ", clamped by LUCENT_GLES2_MINIMUMS" : "");
  auto row = [](const char* name, int have, int min) { std::printf("  %-34s %6d / %d\n", name, have, min); };
  row("GL_MAX_TEXTURE_SIZE", l.max_texture_size, m.max_texture_size);
  row("GL_MAX_RENDERBUFFER_SIZE", l.max_renderbuffer_size, m.max_renderbuffer_size);
  row("GL_MAX_TEXTURE_IMAGE_UNITS", l.max_texture_image_units, m.max_texture_image_units);
  row("GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS", l.max_combined_texture_image_units,
      m.max_combined_texture_image_units);
  row("GL_MAX_VERTEX_ATTRIBS", l.max_vertex_attribs, m.max_vertex_attribs);
  row("GL_MAX_VARYING_VECTORS", l.max_varying_vectors, m.max_varying_vectors);
  row("GL_MAX_VERTEX_UNIFORM_VECTORS", l.max_vertex_uniform_vectors, m.max_vertex_uniform_vectors);
  row("GL_MAX_FRAGMENT_UNIFORM_VECTORS", l.max_fragment_uniform_vectors, m.max_fragment_uniform_vectors);
  std::printf("  %-34s %6d x %d\n", "GL_MAX_VIEWPORT_DIMS", l.max_viewport_dims[0], l.max_viewport_dims[1]);
  std::printf("fragment highp: %s (%d bits precision; mediump %d bits)\n", c.fragment_highp ? "yes" : "no",
              c.fragment_highp_bits, c.fragment_mediump_bits);
  std::printf("extensions (%zu):\n", c.extensions.size());
  for (const auto& e : c.extensions) std::printf("  %s\n", e.c_str());
  if (!c.disabled.empty()) {
    std::printf("disabled by LUCENT_DISABLE_EXTENSIONS (%zu):\n", c.disabled.size());
    for (const auto& e : c.disabled) std::printf("  %s\n", e.c_str());
  }
  return 0;
}

const char* const kProfileHelp =
    "auto's cost profile, PROFILE.json from lucent calibrate (default: llvmpipe's, built in)";

// `lucent calibrate`'s options.
CLI::App* addCalibrate(CLI::App& app, tools::CalibrateOptions& co) {
  CLI::App* c = app.add_subcommand("calibrate", "Measure the costs auto prices plans with on this driver, as a profile");
  c->add_option("-o,--output", co.output, "Profile JSON (for --profile)")->required();
  c->add_option("--size", co.size, "Frame size WxH")->capture_default_str();
  c->add_option("--frames", co.frames, "Timed frames per measurement (medians)")
      ->check(tools::wholeIn(1, 1000))
      ->capture_default_str();
  return c;
}

// `lucent render`'s options.
CLI::App* addRender(CLI::App& app, RenderOptions& ro) {
  CLI::App* render = app.add_subcommand("render", "Render a scene to a PNG");
  render->add_option("SCENE", ro.scene, "Scene file (JSON, version 1)")->required();
  render->add_option("-o,--output", ro.output, "Output PNG (the last frame rendered)")->required()->check(tools::pngPath());
  render->add_option("--method", ro.method, std::string("Lighting method: ") + kMethods)
      ->check(tools::oneOf(tools::methodWords()))
      ->capture_default_str();
  render->add_option("--size", ro.size, "Image size WxH")->capture_default_str();
  render->add_option("--map-size", ro.map_size,
                     "Light-map texels per side, a power of two (default 128 for f16 maps, 256 for l8)")
      ->check(tools::wholeIn(8, 4096));
  render->add_option("--map-budget", ro.map_budget_kib,
                     "Light-map memory, KiB: uses past it read half-size maps, or are lit per pixel")
      ->check(tools::numberIn(1.0, 1048576.0))
      ->capture_default_str();
  render->add_option("--map-format", ro.map_format,
                     "Light-map texels: auto (f16 where OES_texture_half_float_linear exists, else "
                     "l8), l8, or f16 (l8 where unsupported)")
      ->check(tools::oneOf({"auto", "l8", "f16"}))
      ->capture_default_str();
  render->add_option("--tessellate", ro.tessellate, "vertex: split each quad N x N")
      ->check(tools::wholeIn(1, 256))
      ->capture_default_str();
  render->add_option("--budget", ro.budget, "Light passes per surface (planner)")
      ->check(tools::wholeIn(1, 1024))
      ->capture_default_str();
  render->add_option("--merge-budget", ro.merge_budget_mib, "merged/auto: merged-texture memory, MiB")
      ->check(tools::numberIn(0.0, 4096.0))
      ->capture_default_str();
  render->add_flag("--no-clip", ro.no_clip, "Light passes cover whole surfaces, not footprints");
  render->add_option("--error-target", ro.error_target,
                     "auto: estimated 99.9th-percentile levels past which a surface's lights go per pixel")
      ->check(tools::numberIn(0.01, 255.0))
      ->capture_default_str();
  render->add_option("--frames", ro.frames, "Frames to render; orbiting lights move per frame")
      ->check(tools::wholeIn(1, 1000000))
      ->capture_default_str();
  render->add_option("--stats", ro.stats, "Write frame statistics as JSON (-: standard output)");
  render->add_option("--lambert", ro.lambert,
                     "radial, volume: Lambert's term per fragment (from the interpolated normal) or per vertex")
      ->check(tools::oneOf({"fragment", "vertex"}))
      ->capture_default_str();
  render->add_option("--cookie-size", ro.cookie_size, "Spot cookie texels per side, a power of two (default 64)")
      ->check(tools::oneOf({"8", "16", "32", "64", "128", "256"}));
  render->add_option("--table-size", ro.table_size, "Radial falloff table texels (default 1024)")
      ->check(tools::oneOf({"16", "32", "64", "128", "256", "512", "1024", "2048", "4096"}));
  render->add_option("--volume-size", ro.volume_size,
                     "Falloff volume texels per side (default " + std::to_string(render::ShapeDesc::kDefaultVolume) + ")")
      ->check(tools::oneOf({"4", "8", "16", "32", "64"}));
  render->add_flag("--no-volumes", ro.no_volumes,
                   "Planned methods light curved pieces with radial tables even where OES_texture_3D exists");
  render->add_flag("--no-batches", ro.no_batches,
                   "auto draws dense surfaces in tiles, never batched into the half-float light buffer");
  render->add_flag("--no-white", ro.no_white,
                   "auto draws the lights that saturate a surface, never the surface white alone");
  render->add_flag("--no-split", ro.no_split, "auto packs K lights a pass, as multi, never splitting a pass whose lights lie apart");
  render->add_option("--profile", ro.profile, kProfileHelp);
  render->add_flag("--compare", ro.compare,
                   "Render the reference at the last frame too and print max, p99.9, RMSE and PSNR against it");
  render->add_option("--diff", ro.diff, "With --compare: a heat map of the difference, PNG (black: none, white: 255)")
      ->check(tools::pngPath());
  render->add_option("--fail-above", ro.fail_above,
                     "With --compare: exit 1 where p99.9 is above L levels (a check for CI)")
      ->check(tools::wholeIn(0, 255));

  return render;
}

// `lucent plan`'s options.
CLI::App* addPlan(CLI::App& app, PlanOptions& po) {
  CLI::App* plan = app.add_subcommand("plan", "Print the per-surface pass plan as JSON");
  plan->add_option("SCENE", po.scene, "Scene file (JSON, version 1)")->required();
  plan->add_option("-o,--output", po.output, "The plan's JSON (-: standard output)")->capture_default_str();
  plan->add_option("--method", po.method, "multi, merged, radial, volume or auto")->capture_default_str();
  plan->add_flag("--volumes", po.volumes,
                 "Plan for a device with OES_texture_3D (curved pieces may take falloff volumes)");
  plan->add_flag("--batches", po.batches,
                 "Plan for a device with a half-float light buffer (auto may batch dense surfaces' lights)");
  plan->add_flag("--no-split", po.no_split, "auto packs K lights a pass, as multi (docs/planner.md, \"Split passes\")");
  plan->add_option("--budget", po.budget, "Light passes per surface")
      ->check(tools::wholeIn(1, 1024))
      ->capture_default_str();
  plan->add_option("--size", po.size, "Frame size WxH (merged textures follow it)")->capture_default_str();
  plan->add_option("--merge-budget", po.merge_budget_mib, "Merged-texture memory, MiB")
      ->check(tools::numberIn(0.0, 4096.0))
      ->capture_default_str();
  plan->add_option("--error-target", po.error_target,
                   "auto: estimated 99.9th-percentile levels past which a surface's lights go per pixel")
      ->check(tools::numberIn(0.01, 255.0))
      ->capture_default_str();
  plan->add_option("--frame", po.frame, "Frame to plan (orbiting lights move)")
      ->check(tools::wholeIn(0, 100000000))
      ->capture_default_str();
  plan->add_option("--profile", po.profile, kProfileHelp);
  return plan;
}

// `lucent kiosk`'s options.
CLI::App* addKiosk(CLI::App& app, tools::KioskOptions& ko) {
  CLI::App* kiosk = app.add_subcommand("kiosk", "Animate a scene on a display until stopped (SIGINT, SIGTERM)");
  kiosk->add_option("SCENE", ko.scene, "Scene file (JSON, version 1)")->required();
  kiosk->add_option("--platform", ko.platform, "surfaceless, x11, wayland or kms")
      ->check(tools::oneOf({"surfaceless", "x11", "wayland", "kms"}))
      ->capture_default_str();
  kiosk->add_option("--device", ko.device, "kms: DRM device (default: the first card with a connected connector)");
  kiosk->add_option("--connector", ko.connector, "kms: connector name (HDMI-A-1) or index (default: first connected)");
  kiosk->add_option("--mode", ko.mode, "kms: mode WxH or WxH@Hz (default: the preferred mode)");
  kiosk->add_option("--method", ko.method, std::string("Lighting method: ") + kMethods)
      ->check(tools::oneOf(tools::methodWords()))
      ->capture_default_str();
  kiosk->add_option("--size", ko.size, "surfaceless: frame size; x11, wayland: window size, WxH")
      ->capture_default_str();
  kiosk->add_flag("--fullscreen", ko.fullscreen, "x11, wayland: a fullscreen window (the output's size)");
  kiosk->add_option("--frames", ko.frames, "Stop after N frames (default: run until stopped)")
      ->check(tools::wholeIn(1, 2000000000));
  kiosk->add_option("--seconds", ko.seconds, "Stop after S seconds")->check(tools::numberIn(0.001, 1e9));
  kiosk->add_option("--fps", ko.fps,
                    "Pace to F frames a second (default 60 on surfaceless; windows are paced by vsync; 0: unpaced)")
      ->check(tools::numberIn(0.0, 10000.0));
  kiosk->add_option("--swap-interval", ko.swap_interval, "Windows: 1 waits for vsync, 0 does not")
      ->check(tools::wholeIn(0, 1))
      ->capture_default_str();
  kiosk->add_option("--stats", ko.stats, "Write the run's summary as JSON (-: standard output)");
  kiosk->add_option("--screenshot", ko.screenshot,
                    "With --frames: the last frame as shown (read from the window before its swap), PNG")
      ->check(tools::pngPath());
  kiosk->add_option("--profile", ko.profile, kProfileHelp);
  return kiosk;
}

// `lucent view`'s options.
CLI::App* addView(CLI::App& app, tools::ViewOptions& vo) {
  CLI::App* view = app.add_subcommand("view", "Look at a scene in a window: orbit, pan and zoom, methods on keys, reloaded on edit");
  view->add_option("SCENE", vo.scene, "Scene file (JSON, version 1)")->required();
  view->add_option("--platform", vo.platform, "x11 or wayland (a window; the pointer and keys)")
      ->check(tools::oneOf({"x11", "wayland"}))
      ->capture_default_str();
  view->add_option("--method", vo.method, std::string("The first method (m, M switch): ") + kMethods)
      ->check(tools::oneOf(tools::methodWords()))
      ->capture_default_str();
  view->add_option("--size", vo.size, "Window size WxH")->capture_default_str();
  view->add_option("--frames", vo.frames, "Stop after N frames (default: until closed or q)")->check(tools::wholeIn(1, 2000000000));
  view->add_option("--seconds", vo.seconds, "Stop after S seconds")->check(tools::numberIn(0.001, 1e9));
  view->add_option("--screenshot", vo.screenshot, "The last frame as shown, PNG")->check(tools::pngPath());
  view->add_option("--profile", vo.profile, kProfileHelp);
  view->footer(
      "Mouse: left drag orbits, right or middle drag pans, the wheel zooms. Keys: m / M next / previous method, "
      "b / B budget down / up, e / E error target down / up, c p99.9 against the reference, + / - zoom, r reload, "
      "q or Escape quit. The scene file is read again when it changes.");
  return view;
}

// `lucent bench`'s options.
CLI::App* addBench(CLI::App& app, tools::BenchOptions& bo, tools::CorpusOptions& co, bool& stability) {
  CLI::App* bench = app.add_subcommand("bench", "Sweep every method and setting: speed against accuracy, as CSV");
  bench->add_option("SCENE", bo.scenes, "Scene files (JSON, version 1); with --stability, the cases file")
      ->expected(0, -1);
  bench->add_option("-o,--output", bo.output,
                    "Results CSV, one row per scene x method x setting (with --stability: the table, Markdown)")
      ->required();
  bench->add_flag("--stability", stability,
                  "The stability table instead: every case of CASES.json (tests/stability/cases.json) by every "
                  "method against reference, on this driver and as a GLES2-minimum device");
  bench->add_option("--corpus", co.count,
                    "The accuracy sweep instead: N scenes of the random corpus (docs/corpus.md), every lit method "
                    "against reference on three devices, written to -o as Markdown (docs/accuracy.md)")
      ->check(tools::wholeIn(1, 1000000));
  bench->add_option("--seed", co.seed, "--corpus: the first scene's seed")->capture_default_str();
  bench->add_option("--csv", co.csv, "--corpus: every (device, scene, method) row as CSV");
  bench->add_option("--surface-csv", co.surface_csv,
                    "--corpus: every (device, scene, method, surface) row as CSV, with the plan's estimate");
  bench->add_option("--root", co.root, "--corpus: the folder holding assets/ (and ../shared/data)")
      ->capture_default_str();
  bench->add_option("--devices", co.devices, "--corpus: all, driver, minimum or mali400")->capture_default_str();
  bench->add_option("--scenes", co.scenes_dir, "--corpus: write each scene file into this folder");
  bench->add_option("--map-size", co.map_size, "--corpus: light-map texels a side (a power of two >= 8; default 128 f16, 256 l8)");
  bench->add_option("--map-budget", co.map_budget_kib, "Light-map memory of every row, KiB (default 64)")
      ->check(tools::numberIn(1.0, 1048576.0));
  bench->add_flag("--many", co.many, "--corpus: the many-lights tier (256 to 20 000 lights)");
  bench->add_option("--chart", bo.chart, "Chart PNG (and SVG beside it) of the results, by tools/chart.py")
      ->check(tools::pngPath());
  bench->add_option("--size", bo.size, "Image size WxH (--corpus: default 320x192)")->capture_default_str();
  bench->add_option("--lights", bo.lights,
                    "Light counts for the lights sweep, e.g. 1,4,16 (default 1, 2, 4, ... below the scene's)")
      ->delimiter(',')
      ->check(tools::wholeIn(0, 1000000));
  bench->add_flag("--quick", bo.quick, "A short sweep: fewer settings, 5 timed frames a row");
  bench->add_option("--frames", bo.frames, "Timed frames per row (default 5 with --quick, else 41)")
      ->check(tools::wholeIn(1, 100000));
  bench->add_option("--sweep", bo.sweeps,
                    "Only these sweeps' rows, e.g. default,profile (default, lambert, cookie_size, table_size, "
                    "volume_size, map_size, map_format, budget, k, lights, profile)")
      ->delimiter(',')
      ->check(tools::oneOf({"default", "lambert", "cookie_size", "table_size", "volume_size", "map_size", "map_format", "budget", "k", "lights", "profile"}));
  bench->add_option("--profile", bo.profiles,
                    "Cost profiles (lucent calibrate): every row plans with the first; one auto row a scene "
                    "with each (sweep \"profile\")");

  return bench;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lucent: a GLES2 renderer that lights scenes with canonical light maps"};
  app.set_version_flag("--version", "lucent 0.1.0");
  app.require_subcommand(1);

  RenderOptions ro;
  CLI::App* render = addRender(app, ro);
  app.add_subcommand("info", "Print the EGL/GL vendor, version, limits and extensions");
  PlanOptions po;
  CLI::App* plan = addPlan(app, po);
  tools::KioskOptions ko;
  CLI::App* kiosk = addKiosk(app, ko);
  tools::BenchOptions bo;
  bool stability = false;
  tools::CorpusOptions co;
  CLI::App* bench = addBench(app, bo, co, stability);
  tools::CalibrateOptions cal;
  CLI::App* calibrate = addCalibrate(app, cal);
  tools::ViewOptions vo;
  CLI::App* view = addView(app, vo);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << "lucent 0.1.0\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    CLI::App* where = render->parsed()  ? render
                      : plan->parsed()  ? plan
                      : bench->parsed() ? bench
                      : kiosk->parsed() ? kiosk
                      : calibrate->parsed() ? calibrate
                      : view->parsed()      ? view
                                        : &app;
    const std::vector<std::string> args(argv + 1, argv + argc);
    std::fprintf(stderr, "lucent: %s\n", tools::usageLine(e, app, where == &app ? nullptr : where, args).c_str());
    return 2;
  }
  tools::printWarnings(environmentWarnings());
  if (render->parsed()) {
    if (render->get_option("--help")->count() > 0) return 0;
    return runRender(ro, *render);
  }
  if (app.got_subcommand("info")) return runInfo();
  if (calibrate->parsed()) {
    if (calibrate->get_option("--help")->count() > 0) return 0;
    return tools::runCalibrate(cal);
  }
  if (kiosk->parsed()) {
    if (kiosk->get_option("--help")->count() > 0) return 0;
    warnUnusedKiosk(*kiosk, ko);
    return tools::runKiosk(ko);
  }
  if (view->parsed()) {
    if (view->get_option("--help")->count() > 0) return 0;
    return tools::runView(vo);
  }
  if (plan->parsed()) {
    if (plan->get_option("--help")->count() > 0) return 0;
    return runPlan(po);
  }
  if (bench->get_option("--help")->count() > 0) return 0;
  if (co.count > 0) {
    if (stability || !bo.scenes.empty() || bo.quick || bo.frames > 0 || !bo.lights.empty()) {
      std::fprintf(stderr, "lucent: --corpus takes no scenes and no sweep options\n");
      return 2;
    }
    co.output = bo.output;
    co.chart = bo.chart;
    if (bench->get_option("--size")->count() > 0) co.size = bo.size;
    return tools::runCorpus(co);
  }
  if (bo.scenes.empty()) {
    std::fprintf(stderr, "lucent: bench: SCENE is required (or --corpus N)\n");
    return 2;
  }
  if (stability) {
    if (bo.scenes.size() != 1 || !bo.chart.empty() || bo.quick || bo.frames > 0 || !bo.lights.empty()) {
      std::fprintf(stderr, "lucent: --stability takes one cases file and -o (and --size), no sweep options\n%s",
                   bench->help().c_str());
      return 2;
    }
    tools::StabilityOptions so;
    so.cases = bo.scenes[0];
    so.output = bo.output;
    so.size = bo.size;
    return tools::runStability(so);
  }
  bo.map_budget_kib = co.map_budget_kib;
  return tools::runBench(bo);
}
