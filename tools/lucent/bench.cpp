#include "tools/lucent/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "assets/png.hpp"
#include "assets/profile_file.hpp"
#include "assets/scene_file.hpp"
#include "lighting/texgen.hpp"
#include "model/camera.hpp"
#include "lighting/planner.hpp"
#include "lighting/light_math.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "platform/gl_alloc.hpp"
#include "lighting/image_metrics.hpp"
#include "lighting/method.hpp"
#include "render/renderer.hpp"
#include "tools/lucent/common.hpp"

namespace lucent::tools {

namespace {

using render::Method;

// One row's settings; 0 (or -1 for lights) is the renderer's default.
struct Setting {
  Method method = Method::automatic;
  const char* sweep = "default";  // which setting this row varies
  int map_size = 0;
  render::MapFormat format = render::MapFormat::automatic;
  int budget = 0;
  int lights_per_pass = 0;
  int lights = -1;  // the scene's first n lights; -1: all
  int shape_size = 0;  // cookie_size, table_size, volume_size sweeps
  bool lambert_vertex = false;
  int profile = 0;  // index into --profile's files (0: the first, or the built-in one)
};

// The row's setting with its value ("map_size 64", "lights 16"), as the
// CSV's columns hold it; "default" for the defaults' rows.
std::string settingText(const Setting& set, int map_size, const std::string& map_format, int shape_size, int budget,
                        int per_pass, int lights, const std::string& profile) {
  const std::string sweep = set.sweep;
  if (sweep == "default") return sweep;
  if (sweep == "map_size") return sweep + " " + std::to_string(map_size);
  if (sweep == "map_format") return sweep + " " + map_format;
  if (sweep == "cookie_size" || sweep == "table_size" || sweep == "volume_size") return sweep + " " + std::to_string(shape_size);
  if (sweep == "lambert") return sweep + (set.lambert_vertex ? " vertex" : " fragment");
  if (sweep == "budget") return sweep + " " + std::to_string(budget);
  if (sweep == "k") return sweep + " " + std::to_string(per_pass);
  if (sweep == "lights") return sweep + " " + std::to_string(lights);
  if (sweep == "profile") return sweep + " " + profile;
  return sweep;
}

std::vector<Setting> sweepFor(int scene_lights, bool quick, const std::vector<int>& light_counts, int profiles,
                              const std::vector<std::string>& sweeps) {
  std::vector<Setting> rows;
  for (const render::MethodInfo& m : render::methods())
    if (m.benched) rows.push_back({m.method});
  // Lambert's term per vertex instead of per fragment (radial, volume).
  for (Method m : {Method::radial, Method::volume}) {
    Setting s{m, "lambert"};
    s.lambert_vertex = true;
    rows.push_back(s);
  }
  // Cookie, radial table and volume sizes (each at the others' defaults).
  const auto shapeRows = [&](Method m, const char* sweep, std::vector<int> sizes) {
    for (int n : sizes) {
      Setting s{m, sweep};
      s.shape_size = n;
      rows.push_back(s);
    }
  };
  shapeRows(Method::multi, "cookie_size", quick ? std::vector<int>{16, 64} : std::vector<int>{16, 32, 64, 128});
  shapeRows(Method::radial, "table_size", quick ? std::vector<int>{64, 1024} : std::vector<int>{64, 256, 1024, 2048});
  shapeRows(Method::volume, "volume_size", quick ? std::vector<int>{8, 32} : std::vector<int>{8, 16, 32, 64});
  const std::vector<int> sizes = quick ? std::vector<int>{32, 256} : std::vector<int>{16, 32, 64, 128, 256};
  for (Method m : {Method::accumulate, Method::multi})
    for (int n : sizes) rows.push_back({m, "map_size", n});
  for (render::MapFormat f : {render::MapFormat::l8, render::MapFormat::f16})
    rows.push_back({Method::accumulate, "map_format", 0, f});
  if (!quick) {
    for (int b : {1, 2, 4, 16}) rows.push_back({Method::automatic, "budget", 0, render::MapFormat::automatic, b});
    for (int k : {1, 3, 5})
      rows.push_back({Method::multi, "k", 0, render::MapFormat::automatic, 0, k});
  }
  // The first n lights: frame time per added light is the slope.
  std::vector<int> counts;
  for (int n : light_counts)
    if (n >= 0 && n <= scene_lights) counts.push_back(n);
  if (light_counts.empty())
    for (int n = 1; n < scene_lights; n *= quick ? 8 : 2) counts.push_back(n);
  for (int n : counts)
    for (Method m : {Method::accumulate, Method::multi, Method::automatic, Method::reference})
      rows.push_back({m, "lights", 0, render::MapFormat::automatic, 0, 0, n});
  // auto under each cost profile given, side by side in one run.
  for (int i = 0; i < profiles; ++i) {
    Setting s{Method::automatic, "profile"};
    s.profile = i;
    rows.push_back(s);
  }
  if (!sweeps.empty())
    std::erase_if(rows, [&](const Setting& s) { return std::find(sweeps.begin(), sweeps.end(), s.sweep) == sweeps.end(); });
  return rows;
}

// The pixels the lights' footprints cover at frame 0, summed over lights
// and quads: each the window box of its disc on the plane (planeReach; the
// tiles' growth chart: cost against footprint, docs/planner.md).
double footprintPixels(const render::Scene& scene, int width, int height) {
  const render::CameraMatrices cam = render::cameraMatrices(scene.camera, width, height);
  const double eps = render::negligibleFor(scene.lights.size());
  double sum = 0;
  for (const render::Surface& s : scene.surfaces) {
    if (s.mesh) continue;
    const render::SurfaceFrame f = render::surfaceFrame(s.quad);
    for (const render::Light& l : scene.lights) {
      const glm::dvec3 p = render::lightPositionAt(l, 0);
      const double h = glm::dot(f.n, p - f.origin);
      const double reach = std::min(render::influenceRadius(l, eps), render::planeReach(l.attenuation, render::maxChannel(l.color), h, eps));
      if (!(h > 0) || !(reach > h)) continue;
      glm::dvec2 lo, hi;
      render::PixelBox box;
      if (render::footprintRect(s.quad, p - h * f.n, std::sqrt(reach * reach - h * h), lo, hi) &&
          render::pixelBoxOf(cam, width, height, s.quad, lo, hi, box))
        sum += box.area();
    }
  }
  return sum;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

// Charts are drawn by tools/*.py with Debian's python3-matplotlib: from the
// source tree the binary was built from, else where `cmake --install` put
// them (PREFIX/share/lucent beside PREFIX/bin).
static std::string chartScript(const std::string& name) {
  std::string script = LUCENT_CHART_SCRIPT;
  script = script.substr(0, script.rfind('/') + 1) + name;
  if (access(script.c_str(), R_OK) == 0) return script;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return script;
  std::string dir(exe, size_t(n));
  dir = dir.substr(0, dir.rfind('/'));
  const std::string installed = dir + "/../share/lucent/" + name;
  return access(installed.c_str(), R_OK) == 0 ? installed : script;
}

Status drawChart(const std::string& script_name, const std::string& csv, const std::string& chart) {
  const std::string python = "/usr/bin/python3", script = chartScript(script_name);
  if (access(python.c_str(), X_OK) != 0 || access(script.c_str(), R_OK) != 0)
    return platformError("--chart needs " + python + " (python3-matplotlib) and " + script);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return platformError("--chart: cannot start " + python);
  if (pid == 0) {
    const char* argv[] = {python.c_str(), script.c_str(), csv.c_str(), chart.c_str(), nullptr};
    execv(python.c_str(), const_cast<char* const*>(argv));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return platformError("--chart: " + script + " failed on " + csv + " (exit " +
                         std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  return {};
}


const std::vector<std::string>& benchColumns() {
  static const std::vector<std::string> columns = {
      "scene", "method", "sweep", "map_size", "map_format", "shape_size", "shape_format", "lambert", "budget",
      "lights_per_pass", "lights",
      "width", "height", "frames", "frame_ms", "unlit_ms", "reference_ms", "ratio_unlit",
      "ratio_reference", "max_err", "p999_err", "rmse", "psnr", "passes", "draw_calls",
      "program_changes", "texture_binds", "state_changes", "fragments_shaded", "texel_fetches", "texture_bytes",
      "light_map_bytes", "merged_bytes", "resident_bytes", "gl_renderer", "profile", "footprint_pixels"};
  return columns;
}

int runBench(const BenchOptions& opt) {
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  const int width = size->first, height = size->second;
  const int frames = opt.frames > 0 ? opt.frames : opt.quick ? 5 : 41;
  for (const std::string& out : {opt.output, opt.chart})
    if (!out.empty())
      if (Status s = assets::checkOutputPath(out); !s) return fail(s.error());

  std::vector<render::Scene> scenes;
  for (const std::string& file : opt.scenes) {
    auto s = assets::loadScene(file);
    if (!s) return fail(s.error());
    printWarnings(s->warnings);
    scenes.push_back(std::move(s.value()));
  }
  DisplayDesc dd;
  dd.width = width;
  dd.height = height;
  auto display = Display::create(dd);
  if (!display) return fail(display.error());
  const std::string gl_renderer = (*display)->caps().gl_renderer;
  std::vector<render::CostProfile> profiles;
  for (const std::string& file : opt.profiles) {
    auto p = assets::loadProfile(file);
    if (!p) return fail(p.error());
    profiles.push_back(*p);
  }

  std::ostringstream csv;
  const auto& cols = benchColumns();
  for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  csv << "\n";

  const auto t_start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2) == 1;
  int row_count = 0, total_rows = 0;
  for (const render::Scene& s : scenes) total_rows += int(sweepFor(int(s.lights.size()), opt.quick, opt.lights, int(profiles.size()), opt.sweeps).size());
  for (size_t si = 0; si < scenes.size(); ++si) {
    for (const Setting& set : sweepFor(int(scenes[si].lights.size()), opt.quick, opt.lights, int(profiles.size()), opt.sweeps)) {
      ++row_count;
      // The renderer keeps the scene by reference: this copy outlives it.
      render::Scene scene = scenes[si];
      if (set.lights >= 0 && set.lights < int(scene.lights.size())) scene.lights.resize(size_t(set.lights));
      render::RendererDesc d;
      d.width = width;
      d.height = height;
      d.maps.size = set.map_size;
      d.maps.format = set.format;
      d.maps.budget = std::size_t(opt.map_budget_kib * 1024);
      d.budget = set.budget;
      d.lights_per_pass = set.lights_per_pass;
      d.lambert_per_vertex = set.lambert_vertex;
      if (!profiles.empty()) d.costs = profiles[size_t(set.profile)];
      const std::string sweep = set.sweep;
      if (sweep == "cookie_size") d.shapes.cookie_size = set.shape_size;
      if (sweep == "table_size") d.shapes.table_size = set.shape_size;
      if (sweep == "volume_size") d.shapes.volume_size = set.shape_size;
      auto r = render::Renderer::create(**display, scene, d);
      if (!r) return fail(r.error());
      render::Renderer& rr = **r;

      // The method's steady state first: lights that never move merge under
      // auto after kStillFrames frames (docs/planner.md), so the error and
      // the times are taken from the frame after, not from frames before
      // it (frames 0 to kStillFrames are the method's alone).
      const int settled = render::kStillFrames + 1;
      for (int f = 0; f < settled; ++f)
        if (Status st = rr.render(set.method, f); !st) return fail(st.error());
      // Error at that frame: the method against the reference, over covered pixels.
      auto want = renderReference(rr, settled);
      if (!want) return fail(want.error());
      if (Status st = rr.render(set.method, settled); !st) return fail(st.error());
      const render::Image got = rr.readback();
      const render::ImageError err = render::compareImages(got, want->image, want->covered);
      const render::DrawCounters counters = rr.frameCounters();
      const std::uint64_t fragments = rr.countFragments();
      const std::uint64_t fetches = rr.texelFetches();
      const std::size_t merged_bytes = rr.mergedBytes();

      // Timing: method, unlit and reference frames alternate, each to
      // glFinish, after a warm-up of each; medians of each.
      std::vector<double> tm, tu, tr;
      int frame = settled + 1;
      const auto timed = [&](Method m, std::vector<double>* out) -> Status {
        const auto t0 = std::chrono::steady_clock::now();
        if (Status st = rr.render(m, frame); !st) return st;
        glFinish();
        if (out) out->push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        return {};
      };
      for (int i = 0; i < frames + 1; ++i, ++frame) {
        const bool warm = i == 0;
        for (auto [m, out] : {std::pair{set.method, &tm}, std::pair{Method::unlit, &tu}, std::pair{Method::reference, &tr}})
          if (Status st = timed(m, warm ? nullptr : out); !st) return fail(st.error());
      }
      const double ms = median(tm), unlit_ms = median(tu), ref_ms = median(tr);
      const bool maps = render::usesLightMaps(set.method);
      const std::size_t map_bytes = maps ? rr.lightMapBytes() : 0;
      const std::size_t tex_bytes = rr.textureBytes();
      const int map_size = maps && rr.lightMaps() ? rr.lightMaps()->size() : 0;
      const std::string map_format = maps && rr.lightMaps() ? render::mapFormatName(rr.lightMaps()->format()) : "";
      const render::Plan* plan = rr.lastPlan();
      const bool planned = render::isPlanned(set.method);
      // The size the row's cookies, tables or volumes were made at.
      const render::LightShapeCache* shapes = maps ? rr.lightShapes() : nullptr;
      const int shape_size = !shapes                        ? 0
                             : sweep == "cookie_size"       ? shapes->desc().cookie_size
                             : set.method == Method::volume ? shapes->desc().volume_size
                             : set.method == Method::radial ? shapes->desc().table_size
                                                            : 0;
      const bool made = shapes && shapes->cookies() + shapes->tables() + shapes->volumes() > 0;
      const std::string shape_format = made ? (shapes->halfFloat() ? "f16" : "l8") : "";
      char buf[128];
      const auto num = [&](double v, const char* fmt = "%.4f") {
        std::snprintf(buf, sizeof buf, fmt, v);
        return std::string(buf);
      };
      csv << csvField(opt.scenes[si]) << "," << render::methodName(set.method) << "," << set.sweep << ","
          << map_size << "," << map_format << "," << shape_size << "," << shape_format << ","
          << (set.lambert_vertex ? "vertex" : "fragment") << "," << (planned && plan ? plan->budget : 0) << ","
          << (planned && plan ? plan->lights_per_pass : 0) << "," << scene.lights.size() << "," << width << ","
          << height << "," << frames << "," << num(ms) << "," << num(unlit_ms) << "," << num(ref_ms) << ","
          << num(unlit_ms > 0 ? ms / unlit_ms : 0) << "," << num(ref_ms > 0 ? ms / ref_ms : 0) << "," << err.max
          << "," << err.p999 << "," << num(err.rmse) << "," << num(std::min(err.psnr, 99.0), "%.2f") << ","
          << counters.passes << "," << counters.draw_calls << "," << counters.program_changes << ","
          << counters.texture_binds << "," << counters.state_changes << "," << fragments << "," << fetches << "," << tex_bytes
          << "," << map_bytes << "," << merged_bytes << "," << (tex_bytes + map_bytes + merged_bytes) << ","
          << csvField(gl_renderer) << "," << csvField(d.costs.name) << "," << std::llround(footprintPixels(scene, width, height))
          << "\n";
      // A row a line, on a terminal only (a log gets the summary below).
      if (tty)
        std::fprintf(stderr, "bench: [%d/%d] %s %s %s: %.2f ms (unlit %.2f, reference %.2f), p99.9 %d, max %d\n",
                     row_count, total_rows, opt.scenes[si].c_str(), render::methodName(set.method),
                     settingText(set, map_size, map_format, shape_size, planned && plan ? plan->budget : 0,
                                 planned && plan ? plan->lights_per_pass : 0, int(scene.lights.size()), d.costs.name)
                         .c_str(),
                     ms, unlit_ms, ref_ms, err.p999, err.max);
    }
  }
  if (GLenum e = glGetError(); e != GL_NO_ERROR)
    return fail(platformError(glErrorString(e) + " during the bench"));
  if (Status st = assets::writeFileAtomic(opt.output, csv.str()); !st) return fail(st.error());
  if (!opt.chart.empty())
    if (Status st = drawChart("chart.py", opt.output, opt.chart); !st) return fail(st.error());
  std::fprintf(stderr, "bench: %d rows in %.1f s\n", row_count,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return 0;
}

}  // namespace lucent::tools
