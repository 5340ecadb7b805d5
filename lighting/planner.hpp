#pragma once
// The pass planner (docs/architecture.md): pure CPU, no GL. Per frame and per
// surface it gathers the lights that reach the surface, estimates each
// one's largest contribution there, ranks them, packs them into passes of up
// to K lights and stops at the surface's pass budget. Lights past the budget
// fade out continuously; what they (and every cut-off tail) leave out is the
// surface's error bound.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "platform/frame_size.hpp"
#include "model/cost_profile.hpp"
#include "model/camera.hpp"
#include "lighting/box_sums.hpp"
#include "lighting/method.hpp"
#include "lighting/quad_edges.hpp"
#include "model/scene.hpp"
#include "lighting/scene_frame.hpp"
#include "lighting/texgen.hpp"

namespace lucent::render {

// Lights per multi pass within GLES 2.0's guaranteed minimums, not what a
// driver offers: 8 texture units (the albedo and one map per light: 7);
// 8 varying vectors (7 texgen pairs in 4 vec4 plus the uv: 5); 16 fragment
// uniform vectors (7 colours, base colour, ambient: 9).
inline constexpr int kMaxMultiLights = 7;
// Lights per per-pixel (reference) pass within 16 fragment uniform vectors:
// 4 vectors a light after 4 fixed ones.
inline constexpr int kMinReferenceLightsPerPass = 3;
// Light slots per radial or volume pass within the same minimums: 8 varying
// vectors hold the uv, the normal and one vec3 a light plus one a spot's
// cookie; 8 texture units the albedo, one falloff a light and one cookie a
// spot. A spot takes two slots (in multi passes too), and at most 3 spots
// go in a pass (the shaders' cookies).
inline constexpr int kMaxRadialSlots = 6;
// auto takes radial tables on a plane only where they price below this
// share of its plan (Planner::tablesCostLess).
inline constexpr double kTablesMargin = 0.8;
inline constexpr int kMaxSpotsPerPass = 3;
// Passes for `spots` (two slots each) and `points` (one) in passes of `slots`.
int packedPasses(int spots, int points, int slots);
// A surface's first light pass is drawn as its base pass (with ambient)
// when its footprint covers at least this share of the surface.
inline constexpr double kFoldArea = 0.5;
// auto splits a pass (Planner::pack) where that saves this share of its
// cost by the profile (docs/planner.md, "Split passes").
inline constexpr double kSplitSaving = 0.1;

// Light passes per surface: 8 held the goal scenes' auto within its target
// at the lowest frame time measured (docs/accuracy.md has the sweep).
inline constexpr int kDefaultBudget = 8;
// A light that has not moved, nor been edited, for this many frames is
// merged by auto as a static one is, and unmerged the frame it moves
// (docs/planner.md, "Lights that stop moving"): long enough that a light
// dragged or animated in steps (still for a frame or two between moves) is
// not merged and unmerged at each step; short enough that one put down
// merges within a tenth of a second at 60 fps. A merge costs about one
// frame of the light's passes, so it pays back in a frame or two.
inline constexpr int kStillFrames = 4;
// Merged textures in all (RGBA8 or RGBA16F), measured on the static room.
inline constexpr std::size_t kDefaultMergeBudgetBytes = 8u << 20;
// An 8-bit merge of E holds it over this headroom (E / 2 a texel): past it E
// clamps, so such a merge takes lights only while their summed peaks stay
// within it (docs/planner.md, "Merges in 8 bits").
inline constexpr double kMergedHeadroom8 = 2.0;

struct PlanDesc {
  Method method = Method::automatic;  // multi, merged, automatic, radial or volume
  int budget = 0;                     // light passes per surface; 0: kDefaultBudget
  int lights_per_pass = 0;            // K for multi; 0: kMaxMultiLights
  int reference_lights_per_pass = 0;  // 0: kMinReferenceLightsPerPass
  int width = 0, height = 0;          // frame size for on-screen sizes; 0: kDefaultWidth x kDefaultHeight
  std::size_t merge_budget_bytes = 0;  // 0: kDefaultMergeBudgetBytes
  int merged_texel_bytes = 0;          // E merges: 4 (RGBA8) or 8 (RGBA16F); 0: 4
  double merged_texels_per_height = 0;  // irradiance/base-colour merges; 0: 16
  bool clip = true;                   // footprint-clipped multi passes
  double error_target = 0;            // auto: p99.9 levels a surface may miss; 0: 3
  int lattice_steps = 0;              // the light maps' lattice; 0: 16
  // Whether the light maps hold (or may still make, within their memory
  // budget) a map for this use (mix, needed u, brightness); empty: always.
  // A use they refuse is lit per pixel.
  std::function<bool(const Mix&, double, const glm::dvec3&, double)> map_admits;
  // The light maps are 8-bit: a light brighter than kL8MaxBrightness on a
  // surface (b = c / att(h), times its albedo) shows their 1/255 steps, so
  // it is lit per pixel (reference passes) instead.
  bool l8_maps = false;
  // No light maps at all (they could not be made): every light per pixel.
  bool maps = true;
  // Cookies and radial tables (render/light_shapes); false (they could not
  // be made): spots and curved pieces are lit per pixel.
  bool shapes = true;
  // Falloff volumes (OES_texture_3D): a curved piece takes them where the
  // estimated error of every light on it is within half the target (auto,
  // multi, merged; `volume` always), else radial tables.
  bool volumes = false;
  int table_size = 0, volume_size = 0;  // 0: ShapeDesc's defaults
  int cookie_size = 0;                  // 0: ShapeDesc's default
  // The 2D light maps' texels a side and largest extent (0: 128 and 256): a
  // light its maps cannot draw (mapCanDraw), at map_size or at the finer
  // tier's map_fine_size (0: twice map_size; -1: none), is lit per pixel.
  int map_size = 0;
  int map_fine_size = 0;
  double map_max_u = 0;
  // Tiles (docs/planner.md, "Tiles"): where a surface's lights need more
  // than one pass, its screen box is cut where that pays by `costs`.
  bool tiles = true;
  // Batches (docs/planner.md, "Batches"): the device sums light in a
  // half-float light buffer, so auto may draw a dense surface's map lights
  // as footprint quads there, one draw a map, and add albedo x their sum
  // in one pass, where that costs less than its tiles.
  bool batches = false;
  // Per-pixel passes evaluate the contract in highp (false on a device
  // without fragment highp, where they are mediump and miss more).
  bool per_pixel_highp = true;
  // auto: a surface (or tile) that the ambient and its lights take past 1
  // in every channel it has is drawn white, its base pass alone
  // (docs/planner.md, "White surfaces"); false: it draws the few lights
  // that saturate it.
  bool white = true;
  // auto: a map pass is split where its lights lie apart and passes of
  // their own cost less (docs/planner.md, "Split passes"); false: K lights
  // a pass, as multi packs them.
  bool split = true;
  CostProfile costs;
};

// b * albedo past which an 8-bit map's steps (b / 255 in irradiance, half a
// level of rounding each) show as bands: 2 keeps them within one level.
inline constexpr double kL8MaxBrightness = 2.0;
// The one rule for it, which the planner and modulate and accumulate read:
// a light of brightness b (c / att(h), its brightest channel) on albedo a
// (the brightest channel) is drawn per pixel where its maps are 8-bit and
// b * a passes kL8MaxBrightness. Its step then shows as b * a / 2 levels
// and would cut its tail off in bands (found by the stability table's
// h = 0.1 and 0.01 rows: a light just above its surface, b ~ c / h^2).
inline bool tooBrightForL8Map(double brightness, double albedo) { return brightness * albedo > kL8MaxBrightness; }

// What a planned pass draws, apart from the Method a user picks (several
// methods plan passes of several kinds): a surface's merged texture, 2D light
// maps (times cookies for spots), radial tables, falloff volumes, or the
// lighting contract per pixel.
enum class PassKind { merged, map, radial, volume, pixel, batch };
// The ambient a white surface's (or tile's) base pass is drawn with: albedo
// x this clamps to 1 wherever the albedo is 1 / 4096 or more (the planner
// draws nothing white below that), within mediump's range (2^14).
constexpr double kWhiteAmbient = 8192;
// "merged", "map", "radial", "volume", "pixel", "batch": as `lucent plan`
// prints them. A batch pass holds all of a surface's map lights, drawn as
// footprint quads into the light buffer (PlanDesc::batches).
const char* passKindName(PassKind kind);

// A light in a pass: its scene index and fade weight (1 = full strength).
// A near light split between a merge and a per-pixel pass (docs/planner.md,
// "Near lights") has a window W: W > 0 keeps, in the merge, its far field
// (times smoothstep(W / 2, W, d) at distance d from the light); W < 0 keeps,
// per pixel, the rest. 0: the whole light.
struct PlannedLight {
  int light = 0;
  float weight = 1.f;
  float window = 0.f;
  glm::dvec2 lo{0}, hi{1};  // a batch pass's light: its footprint in (a, b), as passes are clipped
};

// One pass on one surface. Lights [first, first + count) of Plan::lights.
// The pass covers the rectangle [lo, hi] of the quad's (a, b) parameters:
// the union of its lights' footprints clipped to the quad, or all of it.
struct PlannedPass {
  // Spots come first among a pass's lights.
  PassKind kind = PassKind::map;
  int first = 0, count = 0;
  int spots = 0;  // multi, radial, volume: the first `spots` lights are projective spots
  glm::dvec2 lo{0, 0}, hi{1, 1};
  int tile = -1;  // in Plan::tiles: drawn only inside it; -1: an untiled surface
  bool clipped() const { return lo != glm::dvec2(0, 0) || hi != glm::dvec2(1, 1); }
};

// A window rectangle of a surface (docs/planner.md, "Tiles"): its passes
// hold only the lights whose footprints meet it and draw only inside it (a
// scissor box), under a pass budget of its own. A surface's tiles cover its
// window box without overlapping, so each pixel takes each light once.
struct PlannedTile {
  PixelBox box;                        // window pixels, y up
  int first_pass = 0, pass_count = 0;  // in Plan::passes
  int lights = 0;                      // lights whose footprints meet it
  int faded = 0;                       // of them, faded by its budget
  double estimated_error = 0;          // as SurfacePlan::estimated_error, for the tile
  bool white = false;                  // as SurfacePlan::white, over the tile's box
};

struct SurfacePlan {
  PassKind kind = PassKind::map;  // merged, or its first pass's kind
  int first_pass = 0, pass_count = 0;    // in Plan::passes
  int first_tile = 0, tile_count = 0;    // in Plan::tiles; 0: untiled
  int first_faded = 0, faded_count = 0;  // in Plan::faded
  int reaching = 0;            // lights whose influence reaches the surface
  // Of those, the lights not drawn because the others saturate the whole
  // surface in every channel (Planner::dropPastSaturation): exact, not faded.
  int saturated = 0;
  // auto: every pixel of it is 1 in each channel its base colour has, from
  // the ambient and its lights at their exact least (docs/planner.md,
  // "White surfaces"). No light pass: its base pass is drawn with the
  // ambient raised to kWhiteAmbient, so that it clamps to 1.
  bool white = false;
  double error_bound = 0;      // 8-bit levels the plan may leave out, at most
  // auto's estimate, in whole levels, of the surface's p99.9 against the
  // reference: light-map fit left-overs, 8-bit rounding per pass and the
  // tails cut past each light's reach, plus the level that any difference
  // can flip (see Planner::planSurface).
  double estimated_error = 0;
  // A merged texture holds albedo x E (one fetch to draw) when the albedo is
  // a base colour, or a texture with whole uv scales whose texels it can
  // align with; else irradiance E that the draw multiplies by the albedo
  // texture. albedo x E is a final colour, held in RGBA8 over a headroom of
  // 2; E is RGBA16F where it can be rendered to and filtered, else RGBA8
  // over the same headroom.
  bool merged_albedo = false;
  // What a merge holds at most: (ambient + the merged lights' peaks), times
  // the albedo's largest channel when it holds albedo x E. An 8-bit merge
  // takes it as its headroom (within 1..2), so dim surfaces keep every bit.
  double merged_peak = 0;
  // Texels, including a ring of one past the quad on every side (NPOT,
  // CLAMP_TO_EDGE, no mipmaps: what GLES 2.0 allows any size).
  int merged_width = 0, merged_height = 0;
};

struct PlanTotals {
  int passes = 0;          // light passes
  int lights_planned = 0;  // (surface, light) pairs drawn
  int faded = 0;           // (surface, light) pairs faded out, partly or wholly (in any of its tiles)
  int saturated = 0;       // (surface, light) pairs left out where the others saturate the surface
  int white = 0;           // surfaces and tiles drawn white (SurfacePlan::white)
  int tiles = 0;           // tiles of tiled surfaces
  int batched = 0;         // (surface, light) pairs drawn in batch passes
  int merged_surfaces = 0;
  std::size_t merged_bytes = 0;  // merged textures and the 8-bit merges' shared target
  double max_error_bound = 0;
};

struct Plan {
  int frame = 0;
  int budget = 0, lights_per_pass = 0;
  std::vector<SurfacePlan> surfaces;  // scene order
  std::vector<PlannedPass> passes;
  std::vector<PlannedTile> tiles;
  std::vector<PlannedLight> lights;
  std::vector<int> faded;
  // Per scene light: the R its radial table or volume spans this frame (its
  // reach, or less where the scene ends sooner; see Planner::update). 0 in
  // a scene of planar surfaces planned for maps, which draws no tables.
  std::vector<double> light_extent;
  PlanTotals totals;
};

// A light's largest contribution on a quad: max(color) * (h / d) / att(d) at
// the quad's point nearest the light's foot (exact for rectangles), and the
// foot's distance h; 0 when the light is behind the plane.
double peakOnQuad(const Light& light, const glm::dvec3& position, const Quad& quad,
                  const SurfaceFrame& frame);

// The rectangle of a quad's (a, b) parameters, within [0, 1]^2, that holds
// the disc of `radius` around `center` (a point of the quad's plane); false
// when the disc misses the quad.
bool footprintRect(const Quad& quad, const glm::dvec3& center, double radius, glm::dvec2& lo,
                   glm::dvec2& hi);

class Planner {
 public:
  Planner(const Scene& scene, const PlanDesc& desc);
  // The plan for `frame`. Buffers are kept across frames, so a steady scene
  // plans without allocating.
  const Plan& update(int frame);
  // The plan for now.frame(), from the per-frame scene data of the same
  // scene, updated by the caller (the renderer plans from its own, so that
  // the planner and every method see one copy of it).
  const Plan& update(const SceneFrame& now);
  const Plan& plan() const { return plan_; }
  // 8-bit merges render into one shared target and are copied out.
  bool mergedInScratch(const SurfacePlan& sp) const { return sp.merged_albedo || desc_.merged_texel_bytes == 4; }
  std::size_t mergedBytes(const SurfacePlan& sp) const {
    // albedo x E is always RGBA8 (see SurfacePlan::merged_albedo).
    return std::size_t(sp.merged_width) * sp.merged_height * (sp.merged_albedo ? 4 : desc_.merged_texel_bytes);
  }
  const PlanDesc& desc() const { return desc_; }
  // Never merges surface s again (its texture could not be made).
  void forbidMerge(int s) {
    forbidden_.resize(merge_ok_.size(), false);
    forbidden_[s] = true;  // kept when the merges are sized again (mergedSizes)
    merge_ok_[s] = false;
  }
  // Never batches again (the light buffer could not be made).
  void forbidBatches() { desc_.batches = false; }
  double cutoff() const { return own_.cutoff(); }  // per-light cut-off level (irradiance)

  // The phases of planning one surface (docs/architecture.md, "The pass
  // planner"): public so that tests run them one at a time
  // (tests/unit/planner_phases_test.cpp) on a planner that has planned its
  // frame once; a surface's phases read and write its SurfaceWork, the
  // candidates and the plan.
  struct Candidate {
    int light = 0;
    double peak = 0;
    glm::dvec2 ab{0};         // the light's foot in (a, b)
    double h = 0;             // its height over the plane
    glm::dvec2 lo{0}, hi{1};  // footprint in (a, b)
    bool in = false;          // within the budget
    std::uint32_t key = 0;    // Morton order of the footprint centre
    bool curved = false;      // on a curved piece (or radial, volume): unclipped
    bool spot = false;        // drawn with a cookie
    // map, radial, volume, or pixel (a spot that cannot be projected, too
    // bright for 8-bit maps, no maps or shapes)
    PassKind pass = PassKind::map;
    double shape_error = 0;   // radial or volume: estimated error, irradiance
    double radial_error = 0;  // a volume candidate's error as radial (see planSurface)
    double merge_error = 0;   // levels its merge's texels miss (see mergedTexelLevels)
    double fit_error = 0;     // its lattice map's left-over over its extent that pixels show (in g; seenFitError)
    bool cut = false;         // its reach ends inside the quad
    double reach = 0;         // on this plane (planeReach): its footprint's edge, from the light
    double window = 0;        // split (splitWindow): per pixel within this distance, merged past it
    int slots() const { return spot ? 2 : 1; }
    // Its footprint's share of the surface.
    double footprintShare() const { return std::min(1.0, (hi.x - lo.x) * (hi.y - lo.y)); }
    // Its footprint disc's radius on the plane: where the sphere of `reach` meets it.
    double discRadius() const { return std::isfinite(reach) ? std::sqrt(std::max(reach * reach - h * h, 0.0)) : 1e30; }
  };
  // Passes a set of lights needs: per pass kind, spots first (see packedPasses).
  struct Counts {
    int spots[3] = {0, 0, 0}, points[3] = {0, 0, 0};  // multi, radial, volume
    int pixel = 0;
    void add(const Candidate& c, int sign);
  };
  // What planning one surface carries from phase to phase.
  struct SurfaceWork {
    int s = 0;
    glm::dvec3 base_color{1};
    double albedo = 1;                 // base_color's largest channel
    glm::dvec2 radius_scale{1};        // |grad a|, |grad b|: a disc's extent in (a, b)
    bool curved = false;               // lit from light-relative coordinates (unclipped)
    double merge_texel = 0;            // the merge's texel spacing
    double left_out = 0;               // irradiance the plan leaves out, at most
    int below_cutoff = 0;              // lights counted at eps at most
    double tails = 0;                  // cut tails, irradiance
    double area_sum = 0;               // footprints' shares of the surface
    int still_count = 0;               // lights a merge may take
    Counts total, taken;               // every candidate; those within the budget
    double threshold = 0;              // peak of the first light left out
    bool all_per_pixel = false, maps_per_pixel = false, curved_per_pixel = false;
    bool skip_merge = false;           // auto: its lights cost less in passes than merged (choose)
    bool merge_moving = false;         // auto: moving lights merge too, the merge redone each frame (choose)
    int merged = 0;                    // lights in the merge
    double merge_texels = 0;           // levels the merge's texels miss, summed
    int budget = 0;                    // passes left after the merge (a tile's own)
    bool tiling = false;               // tilesWanted: its tiles choose per pixel, not choose()
    // auto, a plane: every light from radial tables costs less than the
    // plan choose() found (docs/planner.md, "Tables on a plane"):
    // planSurface gathers it again as a curved piece.
    bool as_radial = false;
    bool past_saturation = false;      // the lights kept take every pixel past saturation's margin
    double saturation_slack = 0;       // and how far past it, in levels, what draws them may fall short
    PixelBox window;                   // its window box (tiles cut it)
    bool in_front = false;             // every corner in front of the eye (window holds)
    double fragments = 0;              // the window box's pixels, or the window's (auto's costs)
    // estimate: its levels besides the passes' rounding, which bound pack's
    // split passes (< 0: the passes' count does not enter it; infinite until
    // estimated: no split).
    double levels_but_rounding = std::numeric_limits<double>::infinity();
    // Fade: weight 0 at the threshold, 1 from (1 + band) x threshold.
    float weightOf(double peak) const;
  };
  // planSurface runs them in this order.
  SurfaceWork beginSurface(int s);
  void gather(SurfaceWork& w, bool drop_saturated = true);
  void footprints(SurfaceWork& w);
  void rank(SurfaceWork& w);
  void choose(SurfaceWork& w);
  void fade(SurfaceWork& w);
  void estimate(SurfaceWork& w);
  // Packs the kept lights into passes; under auto, a planar surface's map
  // pass is split where two passes, each clipped to its lights within
  // `region` (the window box, or the tile's), cost less than one.
  void pack(SurfaceWork& w, const PixelBox* region = nullptr);
  // Tiles (docs/planner.md, "Tiles"): where the lights a surface draws in
  // passes (after its merge) need more than one pass, tile() cuts its
  // window box into tiles, halving them while that saves more fragment
  // work than their passes' draws cost (PlanDesc::costs); planTiles() then
  // runs auto's per-pixel policy, fade, estimate and pack once per tile on
  // the lights whose footprints meet it, each tile under the whole budget.
  // planSurface runs them between choose and fade when tilesWanted().
  struct Leaf {
    PixelBox box;
    std::vector<int> lights;  // indices into candidates(), in rank order
  };
  bool tilesWanted(const SurfaceWork& w) const;
  void tile(SurfaceWork& w);
  void planTiles(SurfaceWork& w);
  // After tile: whether the surface may take one batch pass of its map
  // point lights (PlanDesc::batches), the rest in passes beside it; what
  // the batch would cost (ns) and miss (levels); the batch and those
  // passes. planSurface plans the tiles too and keeps the better
  // (docs/planner.md, "Batches").
  static bool inBatch(const Candidate& c) { return c.pass == PassKind::map && !c.spot; }
  bool batchable(const SurfaceWork& w) const;
  double batchCost() const;
  double batchEstimate(const SurfaceWork& w) const;
  double batchLeftOver() const;  // the batch's lights' maps' left-overs, summed (irradiance)
  void batch(SurfaceWork& w);
  // What surface s's planned passes from `first` on cost, each over its
  // clip box (ns): the tiles' side of that choice.
  double plannedCost(const SurfaceWork& w, int first) const;
  const std::vector<Leaf>& leaves() const { return leaves_; }
  const std::vector<Candidate>& candidates() const { return candidates_; }
  // The frame's start (the lights' data at `now`), which update() runs
  // before the surfaces' phases; and gather alone on surface s after it:
  // every light that reaches the surface and whether it is drawn from a
  // map or per pixel, with no budget, ranks or fades. modulate and
  // accumulate draw their lights from it, so they and the planner decide
  // by the same rules (render/methods/map_lights.cpp); none on a surface
  // out of view, as in a plan (gather itself skips those).
  void begin(const SceneFrame& now);
  const std::vector<Candidate>& gatherOnly(int s);

 private:
  void planSurface(int s);
  // tile()'s parts: the window box of a quad's (a, b) rectangle (false when
  // a corner is behind the eye); what drawing a tile's lights costs, in ns.
  bool windowBox(const Quad& quad, glm::dvec2 lo, glm::dvec2 hi, PixelBox& box) const {
    return pixelBoxOf(camera_, desc_.width, desc_.height, quad, lo, hi, box);
  }
  // footprints: the lights' summed box areas; slots: theirs.
  double tileCost(const PixelBox& box, double footprints, int slots, int budget) const;
  // Each light a pass of its own over its footprint (auto's split passes).
  double tileSplitCost(const PixelBox& box, double footprints, int slots) const;
  // The tile's corners on the surface's plane, in its frame (inPlane); false
  // where a corner's view ray misses the plane in front of the eye.
  template <class InPlane>
  bool tileInPlane(const PixelBox& box, const SurfaceFrame& f, glm::dvec2* corners, const InPlane& inPlane) const;
  // Where the corner rays of a window box meet surface s's plane: the
  // convex region of it that the box sees (false: a ray misses it).
  bool seenCorners(const PixelBox& box, int s, glm::dvec3* corners) const;
  // A tile's part of choose: auto's lights all per pixel there when cheaper.
  void tilePolicy(SurfaceWork& t, const Leaf& leaf);
  std::vector<PixelBox> boxes_;  // per candidate: its footprint's window box
  std::vector<Candidate> batch_rest_;  // batch: the lights drawn in passes beside it
  // tile: the cuts' possible coordinates per axis, the boxes' sums over
  // them, and the leaf each cell between cuts belongs to.
  std::vector<int> cut_x_, cut_y_;
  BoxSums box_sums_;
  std::vector<int> leaf_of_cell_;
  std::vector<BoxSums::Cell> leaf_cells_;  // each leaf's cells
  // A leaf's tile in its surface's plane, set up once for its many discs
  // (not seen: a corner's ray misses the plane, and it keeps every light
  // its box meets).
  struct LeafInPlane {
    bool seen = false;
    glm::dvec2 lo{0}, hi{0}, mid{0};
    QuadEdges edges;
  };
  std::vector<LeafInPlane> leaf_in_plane_;
  struct RankKey {
    double peak;
    int light, index;
  };
  std::vector<RankKey> rank_keys_, rank_scratch_;  // rank's sort
  std::vector<Candidate> ranked_;
  // v[first..] without repeats, ascending; their count.
  int uniqueLights(std::vector<int>& v, std::size_t first);
  std::vector<std::uint32_t> light_mark_;  // uniqueLights' marks, per light
  std::uint32_t mark_ = 0;
  std::vector<Leaf> leaves_;
  std::vector<Candidate> surface_candidates_;  // planTiles: the surface's, while candidates_ holds a tile's
  std::vector<int> light_of_;                  // planTiles: surface_candidates_' lights
  std::vector<double> peak_of_;                // and peaks
  // update()'s end: the plan's totals.
  const Plan& finish();
  // gather's parts: a light on a curved piece or a plane; the tails cut.
  void gatherCurved(std::size_t light, SurfaceWork& w);
  void gatherPlanar(std::size_t light, SurfaceWork& w);
  void cutTails(SurfaceWork& w);
  // Saturation (docs/planner.md, "Saturated surfaces"): the fewest
  // candidates that, with the ambient, take every channel of albedo x E
  // past kSaturationMargin all over the surface are kept; the others are
  // dropped (they cannot change a pixel of it).
  void dropPastSaturation(SurfaceWork& w);
  // Where no few of them saturate the whole: whether the union of each
  // part's fewest saturates every part of the quad in view (then keep_ marks it).
  bool saturatedInParts(const SurfaceWork& w);
  std::vector<std::uint8_t> union_keep_;
  double saturation_slack_ = 0;  // saturatingLights' last kept set: see SurfaceWork::saturation_slack
  struct Part {
    glm::dvec2 lo, hi;  // in (a, b)
    int depth;
  };
  std::vector<Part> parts_;
  // Removes the candidates keep_ does not mark (and the same entries of
  // `alongside`), adding their lights to `dropped`; how many it removed.
  int dropUnkept(std::vector<int>* alongside, std::vector<int>* dropped);
  // Whether the fewest of candidates_ that saturate the convex region of
  // surface s's plane with these 4 corners are fewer than all and fit the
  // budget: then keep_ marks them.
  // white_ok (auto, and not for a part of a union): where the ambient and
  // all of them, each at its exact least, take the region past its white level,
  // none is kept (keep_ all 0) and saturation_white_ says so.
  bool saturatingLights(int s, const glm::dvec3* corners, bool white_ok);
  bool saturation_white_ = false;  // saturatingLights' last answer: white, every light left out
  bool whiteAllowed() const { return desc_.white && desc_.method == Method::automatic; }  // PlanDesc::white
  bool splitAllowed() const { return desc_.split && desc_.method == Method::automatic; }  // PlanDesc::split
  // Whether candidates_ could saturate surface s at all (each at its peak):
  // the cheap test before any region's corners are found. The second form
  // takes their count and summed peaks (planTiles: before a tile's copy).
  bool maySaturate(int s) const;
  bool maySaturate(int s, std::size_t count, double peaks) const;
  // fade's step: whether c's passes fit w's budget beside `taken` (then
  // added to it).
  bool fitsBudget(Counts& taken, const Candidate& c, const SurfaceWork& w) const;
  // radial, volume or pixel for light l on a curved piece whose points
  // lie between d_lo and d_hi from it; its estimated error in `error`.
  PassKind curvedPass(int l, double d_lo, double d_hi, double albedo, double peak, double& error,
                      double& radial_error, bool volumes = true) const;
  // The same for light l over a plane's quad: d_lo its nearest point's
  // distance, d_hi its farthest corner's (under auto, radial or pixel).
  PassKind planePass(int l, const Quad& quad, double d_lo, double albedo, double peak, double& error,
                     double& radial_error) const;
  // Radial tables' passes of `slots` (a spot's cookie one of its two) for
  // `lights`, over `fragments`, unclipped (auto's costs).
  double tablesCost(int slots, int lights, int spots, double fragments) const;
  // What radial tables span for light l (Plan::light_extent).
  double tableExtent(std::size_t l) const;
  // auto: whether a plane's candidates all from radial tables cost less
  // than `planned`, its extents set where so (choose).
  bool tablesCostLess(const SurfaceWork& w, double planned);
  int passesFor(const Counts& n, bool per_pixel) const;
  // A map light's left-over on its surface (estimate): its map's fit, and
  // an 8-bit map's half step, times its peak (irradiance).
  double mapLeftOver(const Candidate& c) const;
  // The map lights' left-overs (levels, as the estimate's lattice term)
  // where they meet on the surface: the most of their summed profiles
  // (seenFitProfile) over a grid of the quad. Infinity where more than
  // kMaxMeetingLights lights ask it, in tiles, on curved pieces and with
  // 8-bit maps.
  double latticeWhereTheyMeet(const SurfaceWork& w);
  // latticeWhereTheyMeet's last answer per surface, by its lights and
  // their positions.
  struct MeetMemo {
    std::uint64_t epoch = ~std::uint64_t(0);
    glm::dvec3 albedo{0};
    std::vector<std::pair<int, glm::dvec3>> key;
    double levels = 0;
  };
  std::vector<MeetMemo> meet_memo_;
  std::vector<std::pair<int, glm::dvec3>> meet_key_;
  // The extent mapCanDrawPair checks a placement at.
  double checkedU(const LightOnSurface& p) const;
  // Light l placed on surface s now, as the renderer places it.
  LightOnSurface placementOn(int s, int l);
  // The least share of a light that surface s may show (seenFitError's
  // dim): a lobe's dim, or 0 on a textured material.
  double seenDim(int s, double dim) const;
  int latticeSteps() const { return desc_.lattice_steps > 0 ? desc_.lattice_steps : 16; }
  // What a light's map may miss (levels) before it is lit per pixel.
  double mapPixelLevels() const;
  // A spot l's cookie left-over at albedo x peak a (irradiance x albedo).
  double cookieLeftOver(int l, double a) const;
  // Levels a surface's merge misses: its 8-bit quantization and its texels.
  double mergeMisses(const SurfaceWork& w) const;
  // Whether a merge may take the candidate (merged: every soft light; auto:
  // the static ones, and moving ones where `moving` (the merge redone each
  // frame: SurfaceWork::merge_moving)).
  bool mergeable(const Candidate& c, double surface_albedo, bool moving = false) const;
  // The candidate's footprint rectangle of (a, b) from its disc, and its Morton key.
  static void placeFootprint(Candidate& c, glm::dvec2 radius_scale);
  // The window W at which a still light too near the plane for the merge's
  // texels splits (near field per pixel, far field merged), or 0; with its
  // far field's peak and the levels the merge's texels miss of it.
  double splitWindow(const Candidate& c, double surface_albedo, double texel, double& far_peak,
                     double& far_levels) const;
  // What passes of per_pass lights cost (ns) over `fragments` pixels, each
  // over about its lights' footprints (`area`: their mean share of them);
  // map passes, or per pixel.
  double passesCost(int lights, int per_pass, bool pixel, double fragments, double area, bool first) const;
  // The same for any kind of pass: `extra_ns` per fragment over a map
  // pass's, `light_ns` per light and fragment.
  double passesCostAt(int lights, int per_pass, double extra_ns, double light_ns, double fragments, double area,
                      bool first) const;
  // mapCanDraw per (surface, light), kept while the light's position,
  // colour and attenuation stay (static lights: computed once). Per
  // surface, the last gather's checks in light order: gather asks in light
  // order too, so a cursor finds each without hashing (map_check_at_), and
  // the checks asked this time replace them: updated in place while they
  // are last time's lights in order (map_checks_in_place_), else gathered
  // in map_checks_next_.
  struct MapCheck {
    int light = -1;
    glm::dvec3 position{std::numeric_limits<double>::quiet_NaN()}, color{0}, k{0};
    bool ok = true;
    double fit_error = 0;
    // The memo's answer for the inputs last asked (with color and k above):
    // a moving light keeps its height and rounded extent over a surface for
    // many frames, and asks the memo only when one of them changes.
    double h = std::numeric_limits<double>::quiet_NaN(), checked_u = 0, dim = 1;
    glm::dvec3 albedo{0};
    bool memo_ok = false;
    double memo_fit_error = 0;
  };
  std::vector<std::vector<MapCheck>> map_checks_;
  std::vector<MapCheck> map_checks_next_;
  std::size_t map_check_at_ = 0;
  bool map_checks_in_place_ = true;
  // mapCanDraw by its inputs, whichever surface asks: a light over many
  // coplanar surfaces (a tiled floor) has the same height and, away from
  // its foot, the same extent over each, frame after frame while its height
  // stays. Two-way set-associative; an entry holds its whole key, so a hit
  // is exact.
  struct MapInputs {
    int light = -1;
    double h = 0, needed_u = 0, dim = 1;
    glm::dvec3 albedo{0}, color{0}, k{0};
    bool textured = false;  // the surface's material
    bool operator==(const MapInputs&) const = default;
  };
  struct MapMemo {
    MapInputs in;
    bool ok = false;
    double fit_error = 0;
    std::uint64_t used = 0;  // frame_count_ when last asked
  };
  std::vector<MapMemo> map_memo_;
  // The memo's entry for `in` (p: the placement it came from), computed there if absent.
  const MapMemo& mapMemo(const MapInputs& in, const LightOnSurface& p, int size, double max_u);
  // PlanDesc::map_fine_size for maps of `size` (0: none).
  int fineSize(int size) const { return desc_.map_fine_size == 0 ? 2 * size : std::max(desc_.map_fine_size, 0); }
  // What a light's height over a plane decides (its reach on the plane,
  // its placement's height terms), kept for the last height asked while
  // the light is unedited: coplanar surfaces (a tiled floor, a wall cut
  // into pieces) ask it once a light, and a light that orbits at one
  // height over them once.
  struct AtHeight {
    std::uint64_t epoch = 0;  // lights_epoch_ when computed; 0 never
    double h = 0;
    double plane_reach = 0;
    bool placed = false;  // `at` computed (only lights its maps may draw ask)
    LightAtHeight at;
  };
  std::vector<AtHeight> at_height_;
  // cutTails' candidates past their reach somewhere on the quad, packed.
  struct CutTail {
    glm::dvec3 position, k;
    double reach2, brightest, h;
  };
  std::vector<CutTail> cut_tails_;
  std::uint64_t frame_count_ = 0;  // begin() calls
  std::uint64_t lights_epoch_ = 0;  // refreshLights' changes
  AtHeight& atHeight(int l, double h);
  // fit_error: the lattice map's left-over over the use's extent.
  bool mapCanDrawPair(int s, int l, const glm::dvec3& albedo, double& fit_error);
  // What light l gives at distance d, head on, capped at eps (a cut tail).
  double tailPast(int l, double d) const;
  void mergedSizes();
  // The lowest height of a light the surface's merge would take (moving
  // ones too where `moving`), over its orbit.
  double minMergedHeight(int surface, bool moving) const;
  glm::dvec3 centreOf(int surface) const { return own_.bounds(size_t(surface)).first; }

  const Scene& scene_;
  PlanDesc desc_;
  CameraMatrices camera_;
  // Surface frames and bounds, and the lights of update(int)'s frame.
  SceneFrame own_;
  // The scene data update() plans from (own_, or the caller's); lights'
  // positions, reach and brightest channels are read from it alone.
  const SceneFrame* now_ = &own_;
  std::vector<glm::dmat2> inv_gram_;  // per quad: (a, b) from dots with u, v
  // Per surface: wholly outside the view volume (no pixel can show it), so
  // planned with no lights (docs/planner.md, "Surfaces out of view").
  std::vector<char> out_of_view_;
  bool tables_ = false;  // curved pieces, or radial or volume: light_extent is read
  std::pair<glm::dvec3, double> scene_bounds_;          // a sphere holding all of them
  // Per light, packed apart from Light (the gather reads them per pair).
  std::vector<glm::dvec3> atten_;
  std::vector<glm::dvec3> least_albedo_;  // per material: base colour x its texture's least texel
  struct Saturating {
    double share = 0;  // its least channel of albedo x E on the surface
    int index = 0;     // in candidates_
    glm::dvec3 least{0};  // what it counts for (saturatingLights)
    glm::dvec3 spare{0};  // what was counted off it for its maps, tables or merge
  };
  std::vector<Saturating> saturating_;  // dropPastSaturation's
  std::vector<std::uint8_t> keep_;
  std::vector<int> saturated_lights_;  // planTiles: lights left out of a tile by its saturation
  std::vector<std::uint8_t> is_spot_;
  std::vector<std::uint8_t> is_still_;  // static or still lights (auto merges them; spots with soft edges)
  std::vector<std::uint8_t> is_flagged_still_;  // static and not orbiting
  // Lights that stop moving: where each has stood since which frame.
  std::vector<int> still_since_;
  std::vector<glm::dvec3> still_position_;
  void noteStillLights(const SceneFrame& now);
  std::vector<double> cookie_error_;    // a spot's cookie's left-overs, relative to its peak; 0 for points
  std::vector<double> spot_edge_;       // cos(cutoff)^exponent: a spot's step at its edge; 0 for points
  // The lights these were computed from: the app may edit the scene's
  // lights between frames (colour, position, on/off), and update() redoes
  // them, and the merged sizes that follow from them, when it has.
  std::vector<Light> lights_seen_;
  void refreshLights();
  // Per light, packed for gather's first test (this frame's position,
  // reach, brightest channel, attenuation terms).
  std::vector<double> px_, py_, pz_, reach_, brightest_, kc_, kl_, kq_;
  std::vector<std::uint8_t> near_;  // per light: within reach of this quad's bounds
  std::vector<double> far_tail_;    // per light: its tail at the quad's bounds; -1 where near
  std::vector<Candidate> candidates_;
  std::vector<int> group_;
  std::vector<int> set_extents_;  // tablesCostLess: the extents it set
  struct PackKey {
    std::uint64_t key;
    int index;
  };
  std::vector<PackKey> pack_keys_;  // pack's sort
  std::vector<bool> merge_ok_;      // per surface, within the merge budget
  std::vector<bool> forbidden_;     // per surface: forbidMerge'd
  std::vector<int> by_size_;
  // mergedSizes: surfaces that only moving lights reach, and the merge
  // sizes their heights ask for.
  struct MovingSize {
    int surface, width, height;
  };
  std::vector<MovingSize> moving_sizes_;
  Plan plan_;
};

}  // namespace lucent::render
