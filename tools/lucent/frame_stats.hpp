#pragma once
// The frame statistics JSON of `lucent render --stats` (docs/command-line.md).
#include <cstdint>
#include <string>
#include <vector>

#include "model/scene.hpp"

namespace lucent::render {

struct FrameTimes {
  double median = 0;
  double min = 0;
  double max = 0;
};

// Summary of per-frame times in milliseconds; zeros for an empty list.
FrameTimes summarizeFrameTimes(std::vector<double> ms);

// Surfaces by kind: quads, planar mesh pieces (light-map methods apply),
// curved mesh pieces (lit per pixel), and the triangles drawn for them.
struct SurfaceCounts {
  int total = 0, quads = 0, planar = 0, curved = 0;
  std::uint64_t triangles = 0;
};
SurfaceCounts countSurfaces(const Scene& scene);

struct FrameStats {
  std::string method;           // as asked for ("auto")
  std::string rendered_method;  // what ran ("reference")
  int width = 0;
  int height = 0;
  int frames = 0;
  int timed_frames = 0;  // frames in frame_ms: all but the first, or the one
  FrameTimes frame_ms;
  std::uint64_t passes = 0;
  std::uint64_t draw_calls = 0;
  std::uint64_t program_changes = 0;
  std::uint64_t texture_binds = 0;
  std::uint64_t state_changes = 0;
  std::uint64_t fragments_shaded = 0;
  std::uint64_t texel_fetches = 0;  // fragments x texture lookups per fragment, per draw
  std::uint64_t texture_bytes = 0;
  std::uint64_t light_map_bytes = 0;
  int light_maps = 0;        // resident canonical maps
  int map_size = 0;
  std::string map_format;    // "l8" or "f16"; empty without light maps
  std::uint64_t fallback_passes = 0;  // per-pixel passes inside a light-map method
  std::uint64_t target_bytes = 0;
  std::uint64_t buffer_bytes = 0;
  std::string gl_renderer;
  std::string gl_version;
  std::string profile;  // auto's cost profile: its name ("llvmpipe (built in)" by default)
  std::string target;  // "fbo" or "pbuffer"
  bool fragment_highp = false;
  std::string precision;  // "highp", or "mediump (reduced accuracy)"
  // The planned methods (multi, merged, auto); zeros otherwise.
  int budget = 0;               // light passes per surface
  int lights_per_pass = 0;      // K
  int merges = 0;               // surfaces re-merged in the last frame
  std::uint64_t merged_bytes = 0;
  int faded = 0;                // (surface, light) pairs faded by the budget
  int batched = 0;              // (surface, light) pairs drawn in batches (docs/planner.md, "Batches")
  int saturated = 0;            // (surface, light) pairs left out where the others saturate (exact)
  double error_bound = 0;       // largest per-surface bound, 8-bit levels
  SurfaceCounts surfaces;
};

std::string toJson(const FrameStats& s);

struct Plan;
// `lucent plan`'s JSON (docs/architecture.md, "The pass planner"): surfaces in scene order.
// With the scene, each surface also says its kind ("quad", "planar",
// "curved") and source, and the totals count them.
std::string planToJson(const Plan& plan, const Scene* scene = nullptr);

}  // namespace lucent::render
