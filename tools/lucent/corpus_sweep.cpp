#include "tools/lucent/corpus_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "tools/corpus/bounds.hpp"
#include "tools/corpus/corpus_score.hpp"
#include "tools/corpus/scene_corpus.hpp"
#include "tools/lucent/bench.hpp"
#include "tools/lucent/common.hpp"

namespace lucent::tools {

namespace {

using render::Method;

struct Device {
  const char* key;
  const char* title;
  std::vector<std::pair<const char*, const char*>> env;
};
const char* const kNoOptional =
    "GL_OES_texture_half_float,GL_OES_texture_half_float_linear,GL_EXT_color_buffer_half_float,"
    "GL_OES_texture_npot,GL_OES_texture_3D,GL_OES_standard_derivatives";
const Device kDevices[] = {
    {"driver", "this driver", {}},
    {"minimum", "a GLES2-minimum device (LUCENT_GLES2_MINIMUMS=1, the optional extensions hidden)",
     {{"LUCENT_GLES2_MINIMUMS", "1"}, {"LUCENT_DISABLE_EXTENSIONS", kNoOptional}}},
    {"mali400", "a Mali-400-class device (the minimums, no half-float textures, no fragment highp)",
     {{"LUCENT_GLES2_MINIMUMS", "1"}, {"LUCENT_DISABLE_EXTENSIONS", kNoOptional},
      {"LUCENT_DISABLE_FRAGMENT_HIGHP", "1"}}},
};

// The q-quantile of `v` (nearest rank), or 0 for none.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, std::size_t(std::ceil(q * double(v.size()))) - (q > 0 ? 1 : 0));
  return v[i];
}

struct Tally {
  std::vector<double> p999, max, bytes;
  int scenes = 0, over = 0, bounded = 0, failed = 0;
  // (scene, surface) pairs of the planned methods: estimate >= measured.
  int pairs = 0, estimate_holds = 0;
  std::vector<double> looseness;  // estimate / measured where measured > 0
  std::vector<std::string> worst;  // seeds over the bound, first few
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v == std::floor(v) && std::abs(v) < 1e9 ? "%.0f" : "%.2f", v);
  return b;
}

std::string kib(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", bytes / 1024.0);
  return b;
}

}  // namespace

// The sections of docs/accuracy.md after the tables: what the bounds are
// and how the reference's passes, the estimate, map memory, extents, edges
// and world offsets work.
constexpr const char* kAccuracyNotes = R"(
## Bounds

What each method's documentation states, in 8-bit levels against `reference` on the same device
(tools/corpus/bounds.hpp holds them; the differential test, tests/gl/corpus_test.cpp, and the
"over bound" column above use them). The light-map column counts a renderer's resident 2D maps,
cookies, radial tables and volumes after each method; the methods run in the table's order on one
renderer, so `auto`'s figure is its own and each later one includes those before it:

| method | p99.9 | max | held |
|---|---|---|---|
| `auto` | 3 (its default `--error-target`) | 12 | on every scene |
| `accumulate` | 3 | - | on every scene (it never fades) |
| `multi`, `merged` | 3 | - | on scenes where the plan fades nothing |
| `radial`, `volume` | - | - | not yet bounded: measured only |
| `modulate`, `vertex`, `reference_mediump` | - | - | baselines: measured only |

These are the goals, and the renderer does not meet them yet on every scene: the "over bound"
column counts the scenes over them. The differential test holds the CI seeds (1 to 150) to them
except the (seed, method) pairs listed in tests/corpus/known_failures.txt, a ratchet: each listed
pair is held to the figures it last measured, and the test says when one is within its bound again.

## The reference's passes

`reference` draws as many lights a pass as the device's fragment uniforms hold (32 at most; 3 at
the GLES2 minimums). One pass rounds to 8 bits once. Past one pass, where the device renders to
half floats (EXT_color_buffer_half_float) and the frame is an FBO, the passes are summed in a
half-float light buffer (8 bytes a pixel, sharing the frame's depth) and copied to the frame once,
clamped. Past 16 passes they are summed in groups of about the root of the passes in a second such
buffer, and each group is added to the sum once, because half floats round too (by up to 2^-11 of
the sum, a pass). Without a half-float target (the GLES2 minimums, a pbuffer frame,
`RendererDesc::light_buffer` off) the passes add on the 8-bit frame, each with its own rounding,
and a pass whose light is under half a level at a pixel adds nothing there. Against the CPU
evaluator (lighting/evaluator.hpp) on the 20 000-light growth scene (docs/planner.md, "Growth") at
800x480, frame 2, every 4th pixel: 625 8-bit passes drew the floor darker throughout, p99.9 5, max
5; one half-float buffer p99.9 2, max 2; in groups p99.9 1, max 1. Test:
Reference.DimLightsOverManyPassesAreSummedInTheLightBuffer (1000 lights of a 100th of a level each:
8-bit passes max 7 on llvmpipe and 0 on softpipe, whose 8-bit blending lost nothing here; the
light buffer 0). The tests that hold a method to a multi-pass golden allow
the golden one rounding where it was summed so, and one a pass where it was not.

## The estimate

`estimated_error` (plan JSON, per surface) is what `auto` decides by: past its `--error-target` a
surface's map lights go per pixel, where that meets the target or gains more than the target; and
where the surface is still past it, its radial tables' and volumes' lights too (43 lights' tables
over a glTF piece, each within the target, summed past it: seed 1000902, auto p99.9 10, now 0). It
is a 99.9th percentile in whole levels, the sum of:

- each map light's lattice fit left-over over the extent it lights on that surface, times its peak
  (a table of left-overs over u to 10 at the nearest of a 64 x 64 grid of mixes counted a dim light
  7.6 from a wall at 11 levels for its 0.3; over seeds 7000 to 7999 the estimates held the measured
  p99.9 as often either way). Only what pixels can show of it: where both the light's falloff and
  its map pass white (the light alone, at its dimmest lobe, past 1 in a channel), the framebuffer's
  clamp shows neither. A clamp moves a sum of lights (none negative) no more than it moves each,
  |min(A + B, 1) - min(A' + B', 1)| <= |min(A, 1) - min(A', 1)| + |min(B, 1) - min(B', 1)|, so
  the sum below still bounds the whole. A textured material's texels may dim a light to nothing:
  there white hides none;
- under `auto`, where those left-overs, summed, would send the surface per pixel (but the largest
  alone would not), their sum where they fall instead of the sum of their largest: each light's
  left-over that pixels show is a profile in u (at the fit's 16 samples, between two the larger
  of theirs), and each cell of a 24 x 24 grid of the quad takes every light's most over the u the
  cell spans (its centre's distance from the light's foot, give or take the cell's half diagonal,
  over the light's height), per channel: the sum takes each light's brightest channel times the
  albedo's brightest, which may be two channels. The most of the cells' sums, for up to 8 map
  lights, kept per surface while its lights stand still (cpu_bench BM_PlanLeftOversMeet: the floor
  below plans in 1.0 us a frame, 34.5 us with both lights orbiting); not in tiles (each would
  grid the whole quad), nor with 8-bit maps, whose half step is everywhere. Seed 5006 of docs/planner.md's oracle: two lights over its floor, 3.5 apart
  and each far past white at its foot, summed 3.0 levels (1.8 and 1.2 of what pixels show),
  estimate 4, so `auto` drew the floor per pixel at 4.22 unlit frames. Per channel they are 1.1
  and 1.2 levels, 2.1 where they fall: estimate 3, and `auto` draws the maps, as `multi` does,
  measured p99.9 2 (test: Planned.LeftOversOfLightsPastWhiteCountWhereTheyMeet);
- the largest of the spots' cookie left-overs: a cookie is point-sampled at texel centres d apart,
  and its lobe cos^n bends by 2n at the axis, so a cell misses n d^2 / 4 of the peak (an exponent of
  128 in a 64-degree cookie of 64 texels measured p99.9 16, max 32: seed 63 of the CI corpus);
- radial tables' and volumes' filtering errors;
- half a level of 8-bit rounding per additive pass, growing like the root of the passes;
- a merge's 8-bit quantization (one level) and its texels: E is point-sampled texels t apart, so a
  light at height h with g ~ 1 - kappa u^2 (kappa = (1 + w_l) / 2 + w_q, plus n / 2 for a spot whose
  axis meets the surface) is missed by kappa (t / h)^2 / 2 of its peak, at most the peak;
- the tails cut past each light's reach: below eps each, summed at the quad's nearest point for the
  lights that miss it and over a 7 x 7 grid of the quad for those cut inside it;
- in a tile (docs/planner.md, "Tiles"), the surface's merge too, whichever way the tile's own lights
  are drawn. Tiles whose lights all went per pixel left the merge out: seed 2000084's floor estimated
  1 where it measured p99.9 8;
- then one level, because two values that differ at all may round a level apart (most estimates
  under the measured figure were 0.5 against 1, and even a surface no light reaches measured 1).

Where the lights a surface keeps take every pixel of it past saturation's margin (1.5 in each
channel its material has; docs/planner.md, "Saturated surfaces"), the output there is 1 whether
drawn or exact, so the estimate is that one level alone, while what the passes miss of those lights
stays within the margin.

A light whose merge texels miss it by more than 4 levels (at its peak, the worst cell) is not merged
but drawn in passes: a merge one screen pixel a texel over a 50 m floor missed a light 0.005 above it
by 75 heights a texel (seed 1000287: auto p99.9 12, max 183).

## Map memory

Resident 2D maps are held to a budget, `LightMapDesc::budget` (`render --map-budget`, KiB; default
64 KiB). The maps the scene's uses need are chosen first (fewest and smallest, below); past the
budget the ones that serve fewest uses per byte are dropped, and the uses left without a map are lit
per pixel, by every light-map method. A light that starts to need a new map later (an orbit the
samples missed, an edit) gets one only while it fits. So a scene of many distinct falloffs costs
time, not memory: tests/scenes/goal_room_orbit.json's maps over its orbits take 135 KiB unbounded;
under a 16 KiB budget its images match the reference as closely (LightMaps.MemoryBudget*). Cookies,
radial tables and volumes are not in the budget; the sweep's light-map column counts them too.

Each map and cookie is stored as one quadrant of its image: both are symmetric about their centre in
s and in t, and the shaders read them at |s| and |t| (texgen spans [-1, 1] over a map). With
CLAMP_TO_EDGE that filters exactly as the whole image did, whose two centre texels are equal, so the
images are the same at a quarter of the memory; the budget went from 256 to 64 KiB with it, the
same eight full-size maps. The cost is one `abs` per fetch in the fragment shader, which makes the
fetch a dependent texture read on GPUs that prefetch from varyings (docs/map_sizes.md).

## Map extents

A canonical map covers u in [-U, U] (u = distance in the plane / height) with N texels a side. Up to
this sweep every mix had one map, whose U was the largest that any of its users needed: a light 0.05
above a floor needs u out to about 50, so the same light's map on a wall 1 away spanned the wall's
whole footprint with a few texels (27% too dark at the peak, in blocky cells). Now a map is made per
(mix, extent class), classes U_k = 0.25 sqrt(2)^k up to 256: a use reads the smallest class that holds
its extent, or a larger one whose texel spacing d still filters its light within half a level
(255 b |laplacian g| d^2 / 16, where b g < 1, b being c / D0 times the surface's albedo, per
channel: a channel saturates on its own, and a light 2.5 in red and 9 in green and blue, judged at
its brightest channel, read a map whose texels spanned a floor where red was not saturated, 10%
dark at its peak: seed 1000501, auto p99.9 22, now 1), and the classes are chosen per mix by interval stabbing,
the fewest maps that serve every use. Each map is made at the map size N, or at N/2 or N/4 where every
light it serves still filters within half a level at that size, or at 2N for a light whose peak N's
texels do not filter (docs/map_sizes.md, "The finer tier"); and a dim light reads the map of the
coarsest lattice (1, 2, 4 or 8 steps, whose points are points of the 16-step one) whose shape fits it
within half a level, so dim lights share a few maps near the simplex' corners. docs/map_sizes.md
holds the accuracy-for-memory trade of N.

## Edges

A light pass clipped to its footprint draws the surface's own triangles inside a scissor box around
the footprint, at GL_EQUAL depth, so it lights exactly the pixels the surface's first pass owns. It
drew a rectangle of its own vertices before, which needed a depth offset, and along a shared edge
that offset let its light onto the neighbour's pixels (seed 1000048: one pixel lit twice, auto max
19, now 1; accumulate went from 40 to 23 scenes over its bound).

Two edge effects remain, each a pixel or two a scene, so they show in `max` but seldom in p99.9.
Both are ties in depth, so any change of coordinates moves them from scene to scene:

- where a face toward the eye meets one facing away (a box seen from above: its top and a side
  facing away), their depths at the edge's pixels differ by less than the depth buffer resolves, and
  the methods' passes can give those pixels to different faces (seed 1000290 measured auto max 15 in
  this sweep's predecessor, and 1 here). A polygon offset on the faces seen from behind, in every
  pass of every method, fixed that seed, but llvmpipe does not offset the same triangle by the same
  depth under every program: one pixel of CI seed 63 went to the other face under `merged` (max 9 ->
  231). It is not used.
- where two surfaces that both face the eye cross (a mesh box sunk into the floor), their depths
  along the line where they cross are equal to the depth buffer's resolution, so both pass the light
  passes' GL_EQUAL test there, and a pixel gets one surface's light and the other's albedo (seed
  1000755 measured max 51, a box's side lit with the floor's light, and 1 here). The reference draws
  up to 32 lights in one pass and is not affected; past that its later passes add at such pixels
  too. (Its groups' sums, past 16 passes, are added over the window, once a pixel: drawn as the
  surfaces, both tied surfaces would pass GL_EQUAL and add a group twice.)

A fix for both needs an owner per pixel that every pass tests (a stencil of surface ids), which GLES2
offers only with a separate stencil buffer. The planned methods' base pass draws the surfaces in the
order every other method's first pass does, so that where depths tie, the same surface is drawn
first under each of them.

## World offsets

Everything the GPU is given is relative to the eye, rounded to a multiple of 16 per axis: vertex
positions, the view-projection matrix, light positions, texgen rows and spot projectors
(model/camera.hpp, `CameraMatrices::origin`). The scene stays in double precision on the CPU, and
the large terms cancel there, so single floats in the shaders hold what is near the camera however
far the scene is from the world's origin. The rounding keeps a scene near the world's origin in its
own coordinates: a floor at y = 0 stays an exact 0 through the shaders' perspective-correct
interpolation, so a light in its plane stays unlit on softpipe too, and fp16 keeps its precision
near the origin. In world
coordinates, positions 6000 m out were single floats 0.5 mm apart: a spot's hard cone edge and the
reference's cos >= cos(cutoff) fell on different sides of pixel centres (seed 1000305: auto max 42,
now 2; 1000685: 16, now 3), and lights millimetres above a surface lost their height under every
method (1000552: auto p99.9 5, now 1; 1000838: 6, now 1). `reference_mediump`, which on llvmpipe is
fp16, went from 255 to 1 / 43 on 1000305.

## What the maps cannot draw

Some (surface, light) pairs no canonical map draws within the bounds, whatever its size; every
light-map method (modulate, accumulate, multi, merged, auto) lights them per pixel instead (counted
as `fallback_passes` for modulate and accumulate, `reference` passes in plans):

- a tail past the largest extent (u = 256): a constant or linear attenuation on a surface the light
  nearly touches. Cut there, a bright constant light left surfaces unlit that the reference
  saturates (seed 1000023: accumulate 255 / 255);
- a mix the lattice's nearest map misses by more than 2 levels (times the light's brightness; for
  `auto`, its `--error-target` less one where that is larger), near the corners of the simplex, where
  a small weight decides the tail: a light 0.13 above a wall with kc = 0.12, kq = 0.15 is 97% constant
  at its foot and quadratic 3 m away, where the pure-constant lattice map is 12 times too bright (seed
  5069: accumulate and multi 183 / 186). The threshold was 6, above the bound of 3: lights the lattice
  fitted 4 to 6 levels off were most of this sweep's accumulate and multi scenes over it (19 and 26
  of 1000; at 2, 2 and 6);
- a peak finer than the map's texels, where the filtering model passes 16 levels;
- a colour c / D0 past 16384 (GLES2's guaranteed mediump range): the map shaders take it as a mediump
  uniform, and a driver that computes mediump in half floats makes it infinite past 65504, which
  times a spot's zero outside its cone is black (seed 103 of the CI corpus, a spot 15.8 above a room
  of c / D0 = 4e5: multi 255 / 255, now 1 / 2);
- a use that the maps' memory budget refuses (above);
- for the planned methods (multi, merged, auto; not yet modulate and accumulate) on a device with
  fragment highp, a spot whose cookie misses its lobe by more than that: 255 times its peak at the
  surface's albedo (1 + its log past 1) times n d^2 / 4 (the estimate's cookie term) where its axis
  meets the surface, 0.45 of that where only its flank does (cos^n ~ exp(-n t^2 / 2) bends by n at
  the axis and by at most 2 n exp(-3/2) past it). An exponent of 128 in a 76-degree cone over a
  floor was drawn from its cookie under multi at p99.9 162, max 172 (the corpus' seed 2000274); now
  0 / 0. Flanks: seeds 1000477, 1000657 and 1000674, multi 16 / 16, 19 / 25 and 9 / 20, now within
  the bound. Without fragment highp, per-pixel passes are mediump and may miss more than the cookie:
  seed 1000717 on a Mali-400-class device, auto max 1 from the cookie and 33 per pixel.

`merged` merges a spot only where its step at the cone's edge is at most 3 levels on the surface (as
`auto` does); a merge's texels blurred a hard edge to 211 levels (seed 5001). Its lobe must also
bend little over the merge's texels (at most 4 levels at its peak, as a point light's falloff must).
`merged` still merges a spot whose lobe its cookie would miss by as much, since a cookie pass is
what it has instead. `auto` does not where per-pixel passes are highp, because it draws a spot per
pixel where the cookie would pass its target. On the corpus' seed 2000084 a spot of exponent 128 was
merged at up to 122 levels' miss beside a floor whose other lights went per pixel: auto measured
p99.9 8, max 22. Now it measures 1 / 1, and seed 2000274 went from 5 / 12 to 0 / 0.
)";

// Every scene on every device, scored by every method: the rows of --csv
// and --surface-csv and each (device, method)'s tally.
struct Sweep {
  std::ostringstream csv, surface_csv;
  std::map<std::string, std::map<Method, Tally>> tallies;
  int load_failures = 0;
  double seconds = 0;
};

Status sweepScenes(const CorpusOptions& opt, const std::vector<const Device*>& devices, std::pair<int, int> size,
                   Sweep& sw) {
  corpus::CorpusDesc cd;
  cd.root = opt.root;
  cd.tier = opt.many ? corpus::Tier::many : corpus::Tier::lights;
  const std::vector<Method>& methods = corpus::scoredMethods();
  sw.csv << "device,seed,method,ok,p999,max,worst_surface,light_map_bytes,faded,fallback_passes,pixels\n";
  sw.surface_csv << "device,seed,method,surface,pixels,p999,max,estimated_error,error_bound,faded,drawn\n";
  const auto started = std::chrono::steady_clock::now();
  for (const Device* dev : devices) {
    auto display = displayAs(dev->env, size.first, size.second);
    if (!display) return display.error();
    auto& by_method = sw.tallies[dev->key];
    for (int k = 0; k < opt.count; ++k) {
      const std::uint64_t seed = opt.seed + std::uint64_t(k);
      if (k % 50 == 0 && ::isatty(2) == 1)  // progress on a terminal; a log gets the summary
        std::fprintf(stderr, "lucent: corpus: %s: scene %d of %d (seed %llu)\n", dev->key, k + 1, opt.count,
                     static_cast<unsigned long long>(seed));
      const std::string text = corpus::generateScene(seed, cd);
      if (!opt.scenes_dir.empty() && dev == devices.front())
        if (Status st = assets::writeFileAtomic(opt.scenes_dir + "/seed-" + std::to_string(seed) + ".json", text); !st)
          return st.error();
      auto scene = assets::parseScene(text, opt.root + "/corpus-" + std::to_string(seed) + ".json");
      if (!scene) {
        ++sw.load_failures;
        std::fprintf(stderr, "lucent: corpus: seed %llu: %s\n", static_cast<unsigned long long>(seed),
                     scene.error().message.c_str());
        continue;
      }
      render::RendererDesc rd;
      rd.width = size.first;
      rd.height = size.second;
      rd.maps.size = opt.map_size;
      rd.maps.budget = std::size_t(opt.map_budget_kib * 1024);
      const corpus::SceneScore score = corpus::scoreScene(**display, *scene, methods, rd, 0);
      if (!score.ok) {
        ++sw.load_failures;
        std::fprintf(stderr, "lucent: corpus: seed %llu: %s\n", static_cast<unsigned long long>(seed),
                     score.error.c_str());
        continue;
      }
      for (const corpus::MethodScore& ms : score.methods) {
        Tally& t = by_method[ms.method];
        sw.csv << dev->key << "," << seed << "," << render::methodName(ms.method) << "," << ms.ok << ","
            << ms.err.p999 << "," << ms.err.max << "," << ms.worst_surface << "," << ms.light_map_bytes << ","
            << ms.faded << "," << ms.fallback_passes << "," << score.covered << "\n";
        if (!ms.ok) {
          ++t.failed;
          continue;
        }
        ++t.scenes;
        t.p999.push_back(ms.err.p999);
        t.max.push_back(ms.err.max);
        t.bytes.push_back(double(ms.light_map_bytes));
        if (auto b = corpus::boundFor(ms.method); b && !(b->unless_faded && ms.faded)) {
          ++t.bounded;
          if (ms.err.p999 > b->p999 || ms.err.max > b->max) {
            ++t.over;
            if (t.worst.size() < 8)
              t.worst.push_back(std::to_string(seed) + " (" + std::to_string(ms.err.p999) + "/" +
                                std::to_string(ms.err.max) + ")");
          }
        }
        for (const corpus::SurfaceScore& ss : ms.surfaces)
          sw.surface_csv << dev->key << "," << seed << "," << render::methodName(ms.method) << "," << ss.surface << ","
                      << ss.pixels << "," << ss.p999 << "," << ss.max << "," << ss.estimated_error << ","
                      << ss.error_bound << "," << ss.faded << "," << render::passKindName(ss.drawn) << "\n";
        for (const corpus::SurfaceScore& ss : ms.surfaces) {
          if (ss.estimated_error < 0) continue;
          ++t.pairs;
          t.estimate_holds += ss.estimated_error + 1e-9 >= ss.p999;
          if (ss.p999 > 0) t.looseness.push_back(ss.estimated_error / ss.p999);
        }
      }
    }
  }
  sw.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return {};
}

// docs/accuracy.md: how it was made, per device the methods' figures and
// the estimate's, then kAccuracyNotes.
std::string accuracyMarkdown(const CorpusOptions& opt, const std::vector<const Device*>& devices, const Sweep& sw) {
  const std::vector<Method>& methods = corpus::scoredMethods();
  std::ostringstream md;
  md << "# Accuracy over the random scene corpus\n\n"
     << "Generated by `lucent bench --corpus " << opt.count << " --seed " << opt.seed << " --size " << opt.size
     << (opt.many ? " --many" : "") << (opt.map_size ? " --map-size " + std::to_string(opt.map_size) : "") << (opt.map_budget_kib > 0 ? " --map-budget " + fmt(opt.map_budget_kib) : "") << " -o " << opt.output
     << (opt.chart.empty() ? "" : " --chart " + opt.chart) << "` in " << fmt(std::round(sw.seconds))
     << " s. The scenes are those of docs/corpus.md (seeds " << opt.seed << " to " << opt.seed + opt.count - 1
     << "); each method is rendered at frame 0 and compared with `reference` on the same device, in 8-bit "
     << "levels over the pixels the scene covers. The bounds are in the section \"Bounds\" below; "
     << "`modulate`, `vertex` and `reference_mediump` are baselines with none. Scenes that failed to load or "
     << "render: " << sw.load_failures << ".\n";
  if (!opt.chart.empty()) {
    // The chart beside the Markdown is linked by its name.
    const auto slash = opt.chart.rfind('/');
    const std::string same_dir = opt.output.substr(0, opt.output.rfind('/') + 1);
    const std::string name = opt.chart.compare(0, same_dir.size(), same_dir) == 0 ? opt.chart.substr(same_dir.size())
                                                                                 : opt.chart.substr(slash + 1);
    md << "\n![Per device, the share of scenes within x levels of the reference, per method: p99.9 (top), "
       << "max (bottom); the dashed lines are the bounds](" << name << ")\n";
  }
  for (const Device* dev : devices) {
    auto by_method = sw.tallies.at(dev->key);  // a copy: operator[] makes empty tallies
    md << "\n## On " << dev->title << "\n\n"
       << "| method | scenes | p99.9: median | 90th | 99th | worst | max: median | 90th | 99th | worst | "
          "over bound | light maps KiB: median | 99th | worst |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (Method m : methods) {
      const Tally& t = by_method[m];
      const auto b = corpus::boundFor(m);
      std::string over = "-";
      if (b) {
        over = std::to_string(t.over) + " of " + std::to_string(t.bounded);
        if (!t.worst.empty()) {
          over += ": ";
          for (std::size_t i = 0; i < t.worst.size(); ++i) over += (i ? ", " : "") + t.worst[i];
        }
      }
      md << "| " << render::methodName(m) << " | " << t.scenes << (t.failed ? " (" + std::to_string(t.failed) + " failed)" : "")
         << " | " << fmt(quantile(t.p999, 0.5)) << " | " << fmt(quantile(t.p999, 0.9)) << " | "
         << fmt(quantile(t.p999, 0.99)) << " | " << fmt(quantile(t.p999, 1)) << " | " << fmt(quantile(t.max, 0.5))
         << " | " << fmt(quantile(t.max, 0.9)) << " | " << fmt(quantile(t.max, 0.99)) << " | "
         << fmt(quantile(t.max, 1)) << " | " << over << " | " << kib(quantile(t.bytes, 0.5)) << " | "
         << kib(quantile(t.bytes, 0.99)) << " | " << kib(quantile(t.bytes, 1)) << " |\n";
    }
    md << "\nThe planned methods' estimate (`estimated_error`, per surface) against the measured p99.9 of "
          "that surface:\n\n| method | (scene, surface) pairs | estimate >= measured | median estimate / measured |\n"
          "|---|---|---|---|\n";
    for (Method m : {Method::multi, Method::merged, Method::automatic}) {
      const Tally& t = by_method[m];
      char rate[32];
      std::snprintf(rate, sizeof rate, "%.2f%%", t.pairs ? 100.0 * t.estimate_holds / t.pairs : 0.0);
      md << "| " << render::methodName(m) << " | " << t.pairs << " | " << rate << " | "
         << fmt(quantile(t.looseness, 0.5)) << " |\n";
    }
  }
  md << kAccuracyNotes;
  return md.str();
}

int runCorpus(const CorpusOptions& opt) {
  auto size = parseSize(opt.size);
  if (!size) return fail(size.error());
  if (opt.count < 1) return fail(usageError("--corpus: expected a number of scenes >= 1"));
  if (Status s = assets::checkOutputPath(opt.output); !s) return fail(s.error());
  for (const std::string* path : {&opt.csv, &opt.surface_csv, &opt.chart})
    if (!path->empty())
      if (Status s = assets::checkOutputPath(*path); !s) return fail(s.error());
  if (opt.map_size != 0 && (opt.map_size < 8 || (opt.map_size & (opt.map_size - 1)) != 0))
    return fail(usageError("--map-size: " + std::to_string(opt.map_size) + " is not a power of two >= 8"));
  std::vector<const Device*> devices;
  for (const Device& d : kDevices)
    if (opt.devices == "all" || opt.devices == d.key) devices.push_back(&d);
  if (devices.empty())
    return fail(usageError("--devices: expected all, driver, minimum or mali400, got '" + opt.devices + "'"));

  Sweep sw;
  if (Status st = sweepScenes(opt, devices, *size, sw); !st) return fail(st.error());
  if (!opt.csv.empty())
    if (Status st = assets::writeFileAtomic(opt.csv, sw.csv.str()); !st) return fail(st.error());
  if (!opt.surface_csv.empty())
    if (Status st = assets::writeFileAtomic(opt.surface_csv, sw.surface_csv.str()); !st) return fail(st.error());
  if (Status st = assets::writeFileAtomic(opt.output, accuracyMarkdown(opt, devices, sw)); !st) return fail(st.error());
  if (!opt.chart.empty()) {
    // The chart reads the rows as --csv writes them (a file beside the
    // chart where --csv names none).
    const std::string rows = opt.csv.empty() ? opt.chart + ".csv" : opt.csv;
    if (opt.csv.empty())
      if (Status st = assets::writeFileAtomic(rows, sw.csv.str()); !st) return fail(st.error());
    const Status st = drawChart("corpus_chart.py", rows, opt.chart);
    if (opt.csv.empty()) std::remove(rows.c_str());
    if (!st) return fail(st.error());
  }
  std::fprintf(stderr, "lucent: corpus: %d scenes x %zu devices in %.0f s\n", opt.count, devices.size(), sw.seconds);
  return 0;
}

}  // namespace lucent::tools
