#include "tools/lucent/frame_stats.hpp"

#include <algorithm>
#include <cmath>

#include "lighting/method.hpp"
#include "lighting/planner.hpp"

#include <nlohmann/json.hpp>

namespace lucent::render {

FrameTimes summarizeFrameTimes(std::vector<double> ms) {
  FrameTimes t;
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  t.median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  t.min = ms.front();
  t.max = ms.back();
  return t;
}

std::string toJson(const FrameStats& s) {
  nlohmann::ordered_json j;
  j["method"] = s.method;
  j["rendered_method"] = s.rendered_method;
  j["width"] = s.width;
  j["height"] = s.height;
  j["frames"] = s.frames;
  j["timed_frames"] = s.timed_frames;
  j["frame_ms"] = {{"median", s.frame_ms.median}, {"min", s.frame_ms.min}, {"max", s.frame_ms.max}};
  j["passes"] = s.passes;
  j["draw_calls"] = s.draw_calls;
  j["program_changes"] = s.program_changes;
  j["texture_binds"] = s.texture_binds;
  j["state_changes"] = s.state_changes;
  j["fragments_shaded"] = s.fragments_shaded;
  j["texel_fetches"] = s.texel_fetches;
  j["texture_bytes"] = s.texture_bytes;
  j["light_map_bytes"] = s.light_map_bytes;
  j["light_maps"] = s.light_maps;
  j["map_size"] = s.map_size;
  j["map_format"] = s.map_format;
  j["fallback_passes"] = s.fallback_passes;
  j["target_bytes"] = s.target_bytes;
  j["buffer_bytes"] = s.buffer_bytes;
  j["gl_renderer"] = s.gl_renderer;
  j["profile"] = s.profile;
  j["gl_version"] = s.gl_version;
  j["target"] = s.target;
  j["fragment_highp"] = s.fragment_highp;
  j["precision"] = s.precision;
  j["budget"] = s.budget;
  j["lights_per_pass"] = s.lights_per_pass;
  j["merges"] = s.merges;
  j["merged_bytes"] = s.merged_bytes;
  j["faded"] = s.faded;
  j["batched"] = s.batched;
  j["saturated"] = s.saturated;
  j["error_bound"] = s.error_bound;
  j["surfaces"] = {{"total", s.surfaces.total},
                   {"quads", s.surfaces.quads},
                   {"planar", s.surfaces.planar},
                   {"curved", s.surfaces.curved},
                   {"triangles", s.surfaces.triangles}};
  return j.dump(2) + "\n";
}

SurfaceCounts countSurfaces(const Scene& scene) {
  SurfaceCounts c;
  for (const Surface& s : scene.surfaces) {
    ++c.total;
    if (!s.mesh) {
      ++c.quads;
      c.triangles += 2;
      continue;
    }
    ++(s.planar ? c.planar : c.curved);
    c.triangles += s.mesh->vertices.size() / 3;
  }
  return c;
}

namespace {
const char* surfaceKind(const Surface& s) { return !s.mesh ? "quad" : s.planar ? "planar" : "curved"; }
}  // namespace

std::string planToJson(const Plan& plan, const Scene* scene) {
  nlohmann::ordered_json j;
  j["frame"] = plan.frame;
  j["budget"] = plan.budget;
  j["lights_per_pass"] = plan.lights_per_pass;
  nlohmann::ordered_json surfaces = nlohmann::ordered_json::array();
  for (size_t s = 0; s < plan.surfaces.size(); ++s) {
    const SurfacePlan& sp = plan.surfaces[s];
    nlohmann::ordered_json js;
    js["index"] = s;
    // merged, or its first pass's kind; "white": no light pass (SurfacePlan::white)
    js["drawn"] = sp.white ? "white" : passKindName(sp.kind);
    if (scene && s < scene->surfaces.size()) {
      js["kind"] = surfaceKind(scene->surfaces[s]);
      if (!scene->surfaces[s].source.empty()) js["source"] = scene->surfaces[s].source;
    }
    js["reaching"] = sp.reaching;
    // Lights left out because the others saturate the surface (exact).
    if (sp.saturated > 0) js["saturated"] = sp.saturated;
    nlohmann::ordered_json passes = nlohmann::ordered_json::array();
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i) {
      const PlannedPass& p = plan.passes[i];
      nlohmann::ordered_json jp;
      jp["kind"] = passKindName(p.kind);
      std::vector<int> lights;
      std::vector<double> weights, windows;
      bool windowed = false;
      for (int k = p.first; k < p.first + p.count; ++k) {
        lights.push_back(plan.lights[k].light);
        weights.push_back(std::round(plan.lights[k].weight * 1000.0) / 1000.0);
        windows.push_back(std::round(plan.lights[k].window * 1e4) / 1e4);
        windowed = windowed || plan.lights[k].window != 0.f;
      }
      jp["lights"] = lights;
      // Projective spots (cookies) among them: the first `spots` lights.
      if (p.spots > 0) jp["spots"] = p.spots;
      jp["weights"] = weights;
      // Near lights split between the merge and a per-pixel pass (PlannedLight::window).
      if (windowed) jp["windows"] = windows;
      jp["rect"] = {p.lo.x, p.lo.y, p.hi.x, p.hi.y};
      if (p.tile >= 0) jp["tile"] = p.tile - sp.first_tile;  // in the surface's "tiles"
      passes.push_back(jp);
    }
    js["passes"] = passes;
    if (sp.tile_count > 0) {
      // Window pixels [x0, y0, x1, y1), y up; each tile's passes, lights, faded.
      nlohmann::ordered_json tiles = nlohmann::ordered_json::array();
      for (int i = sp.first_tile; i < sp.first_tile + sp.tile_count; ++i) {
        const PlannedTile& t = plan.tiles[i];
        tiles.push_back({{"box", {t.box.x0, t.box.y0, t.box.x1, t.box.y1}},
                         {"passes", t.pass_count},
                         {"lights", t.lights},
                         {"faded", t.faded},
                         {"estimated_error", t.estimated_error}});
        if (t.white) tiles.back()["white"] = true;
      }
      js["tiles"] = tiles;
    }
    js["faded"] = std::vector<int>(plan.faded.begin() + sp.first_faded,
                                   plan.faded.begin() + sp.first_faded + sp.faded_count);
    js["error_bound"] = sp.error_bound;
    js["estimated_error"] = std::round(sp.estimated_error * 1000.0) / 1000.0;
    if (sp.kind == PassKind::merged) js["merged_size"] = {sp.merged_width, sp.merged_height};
    surfaces.push_back(js);
  }
  j["surfaces"] = surfaces;
  const PlanTotals& t = plan.totals;
  j["totals"] = {{"surfaces", plan.surfaces.size()},
                 {"passes", t.passes},
                 {"tiles", t.tiles},
                 {"lights_planned", t.lights_planned},
                 {"faded", t.faded},
                 {"batched", t.batched},
                 {"saturated", t.saturated},
                 {"white", t.white},
                 {"merged_surfaces", t.merged_surfaces},
                 {"merged_bytes", t.merged_bytes},
                 {"max_error_bound", t.max_error_bound}};
  if (scene) {
    const SurfaceCounts c = countSurfaces(*scene);
    j["totals"]["quads"] = c.quads;
    j["totals"]["planar_surfaces"] = c.planar;
    j["totals"]["curved_surfaces"] = c.curved;
    j["totals"]["triangles"] = c.triangles;
  }
  return j.dump(2) + "\n";
}

}  // namespace lucent::render
