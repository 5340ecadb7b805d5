#include "lighting/planner.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <cmath>
#include <limits>

#include "lighting/light_math.hpp"
#include "lighting/light_shapes_math.hpp"

namespace lucent::render {

namespace {

// Images are compared in whole levels: two values that differ by any
// delta > 0 may round floor(delta) + 1 levels apart (a difference of 0.1
// flips a level on one pixel in ten). Most of the corpus' estimates under
// the measured p99.9 were 0.5 against 1. Even a surface no light reaches
// is drawn by another program than the reference's and measured a level
// off on 24 of 1471 corpus surfaces: so never less than 1.
double wholeLevels(double delta) { return std::floor(std::max(delta, 0.0)) + 1; }

// Half a level of 8-bit rounding per additive pass, growing like the root
// of the passes (estimate; docs/accuracy.md, "The estimate").
double roundingLevels(int passes) { return 0.5 * std::sqrt(double(passes)); }

// Whether a first light pass folds into the base pass (Planned::draw): in a
// tile, where its clip box covers kFoldArea of the tile's; untiled, where
// its (a, b) extent covers kFoldArea of the quad.
bool foldsIntoBase(bool tiled, const PixelBox& box, const PixelBox& tile, glm::dvec2 extent) {
  return tiled ? box.area() >= kFoldArea * tile.area() : extent.x * extent.y >= kFoldArea;
}

// A merge evaluates every merged light per texel once; past this many a
// surface's lights are ranked with its moving ones instead.
constexpr int kMaxMergedLights = 256;
constexpr int kMinMergedSize = 8, kMaxMergedSize = 1024;
// Past this many albedo texels per on-screen pixel a merge holds E rather
// than albedo x E at the albedo's texels (memory follows the screen).
constexpr double kAlignedTexelsPerPixel = 2;
// Texels per light height of E and base-colour merges. Bilinear filtering
// misses about 3 E0 / (8 n^2) at a light's peak E0: 0.4 levels at n = 16.
// Measured on goal_room_static (8-bit merges over headroom 2): 16 and 32
// both max 3, p99.9 2; merged / unlit 1.15-1.19 at 16 against 1.22-1.26 at
// 32 (walls 130x66 against 258x130).
constexpr double kTexelsPerHeight = 16;
// Tiles (see Planner::tile): no side under this many pixels, at most this
// many halvings and tiles a surface. 16 pixels: on llvmpipe a tile's pass
// (7.6 us) costs what 3100 fragments of one more map light do (2.42 ns).
constexpr int kMinTilePixels = 16;
constexpr int kMaxTileDepth = 8;
constexpr std::size_t kMaxTiles = 1024;
// Where map lights' left-overs meet (Planner::latticeWhereTheyMeet): at
// most this many lights, over this many cells a side of the quad.
// (Seed 5006's floor, two lights orbiting: 34.5 us a frame, all of its
// planning; cpu_bench BM_PlanLeftOversMeet.)
constexpr int kMaxMeetingLights = 8, kMeetingGrid = 24;
// A batch's draws, guessed before its maps are known (Planner::batchCost).
constexpr double kBatchLightsPerMap = 64, kBatchMaps = 64;
// A light ranked past the budget has weight 0; lights above it reach full
// weight once their peak is (1 + kFadeBand) times the first excluded one's.
constexpr double kFadeBand = 1.0;
// A static spot merges (auto) where its step at the cone's edge, on this
// surface, is at most this many levels: bilinear filtering of the merge
// spreads the step over a texel, so a pixel there may be off by it.
constexpr double kMergedSpotEdgeLevels = 3;
// A light merges only where its merge's texels miss it by at most this
// (levels at its peak, the worst cell: gltf_room_spots' wall spot, 3.9 by
// this model, measures max 3 merged).
constexpr double kMergedTexelLevels = 4;
// A split light's far field (splitWindow) is held to a level: its window
// only doubles for it, and the surface's estimate keeps room for the rest.
constexpr double kSplitFarLevels = 1;
// Past this many lights cut inside a quad, their tails count eps each
// instead of being summed over samples of it.
constexpr int kMaxTailLights = 256;
// A surface's kept lights saturate it only where their least albedo x E
// reaches this (dropPastSaturation): a third of it to spare.
constexpr double kSaturationMargin = 1.5;
// A surface that no few lights saturate whole is tested in parts of its
// quad (saturatedInParts): quarters, this many times at most, while the
// parts' tests cost at most this many candidates' in all.
constexpr int kSaturationDepth = 3;
constexpr std::size_t kSaturationWork = 16384;
// A region is white (SurfacePlan::white) where the ambient and all its
// lights, each at its exact least, take its least albedo x E a level past 1
// (highp: the reference's float sums are a millionth off), or 4 where the
// reference is drawn in mediump (its sums a few levels off), so that the
// reference clamps it to 1 as well.
constexpr double kWhiteLevelHighp = 1 + 1 / 255.0, kWhiteLevelMediump = 1 + 4 / 255.0;

// What bilinear filtering of a merge with texels `texel` apart misses of a
// light at height h: E is point-sampled at texel centres, so a cell's
// centre misses laplacian(E) texel^2 / 8, and at the peak E = b g(u) with
// g ~ 1 - kappa u^2 (kappa = (1 + w_l) / 2 + w_q for the light's mix), so
// laplacian(E) = 4 kappa b / h^2. Capped at the peak itself. A texel of
// one screen pixel over a 50 m floor is 75 heights of a light 0.005 above
// it: the corpus' seed 1000287 measured p99.9 12, max 183 under auto.
// A spot's lobe cos^n adds n / 2 to kappa (as if it pointed at its foot).
double mergedTexelLevels(double peak_levels, const glm::dvec3& k, double h, double texel, double lobe) {
  const double d0 = d0For(k, h);
  const double kappa = (d0 > 0 ? 0.5 + (0.5 * k.y * h + k.z * h * h) / d0 : 1.5) + lobe;
  const double du = texel / h;
  return peak_levels * std::min(1.0, kappa * du * du / 2);
}
// auto's default target: a 99.9th percentile, in levels (docs/accuracy.md, "Bounds").
constexpr double kDefaultErrorTarget = 3;

// The least 2^(k/8) (k an integer) at or above u > 0: u's octave from its
// exponent, the step within it from a table (no log2 or exp2 a pair).
double eighthOctaveCeil(double u) {
  static const std::array<double, 9> kSteps = [] {
    std::array<double, 9> a{};
    for (int k = 0; k <= 8; ++k) a[size_t(k)] = std::exp2(k / 8.0);
    return a;
  }();
  // The first step at or above m in [1, 2): the count of those below it
  // (no branches to mispredict).
  const auto step = [](double m) {
    std::size_t k = 0;
    for (std::size_t j = 0; j < 8; ++j) k += kSteps[j] < m ? 1 : 0;
    return kSteps[k];
  };
  // A positive normal u = m 2^E from its bits (frexp and ldexp were most of
  // this, asked of every light a frame); m's step times 2^E is exact, as
  // ldexp is. Any other u through frexp.
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(u);
  const std::uint64_t biased = bits >> 52;  // the exponent, where the sign is 0
  constexpr std::uint64_t kMantissa = (std::uint64_t(1) << 52) - 1;
  if (biased >= 1 && biased <= 2046)
    return step(std::bit_cast<double>((bits & kMantissa) | (std::uint64_t(1023) << 52))) *
           std::bit_cast<double>(biased << 52);
  int e = 0;
  const double m = 2 * std::frexp(u, &e);  // u = m 2^(e-1), m in [1, 2)
  return std::ldexp(step(m), e - 1);
}

std::uint32_t spread16(std::uint32_t x) {
  x &= 0xffff;
  x = (x | (x << 8)) & 0x00ff00ff;
  x = (x | (x << 4)) & 0x0f0f0f0f;
  x = (x | (x << 2)) & 0x33333333;
  x = (x | (x << 1)) & 0x55555555;
  return x;
}
// Morton order of a point of the unit square: neighbours share passes, so
// each pass's footprint rectangle stays small.
std::uint32_t mortonKey(glm::dvec2 ab) {
  const auto q = [](double v) { return std::uint32_t(std::clamp(v, 0.0, 1.0) * 65535.0); };
  return spread16(q(ab.x)) | (spread16(q(ab.y)) << 1);
}

// Descending by peak, ties in the order given: a stable LSD radix sort of
// the peaks' bits, 8 at a time (a double's bits, sign folded, order as the
// double does), skipping the digits that every key shares.
template <class Key>
void sortByPeakDescending(std::vector<Key>& v, std::vector<Key>& scratch) {
  const std::size_t n = v.size();
  const auto descending = [](double peak) {
    std::uint64_t u;
    std::memcpy(&u, &peak, sizeof u);
    constexpr std::uint64_t sign = std::uint64_t(1) << 63;
    return ~((u & sign) ? ~u : u ^ sign);
  };
  std::array<std::array<std::uint32_t, 256>, 8> counts{};
  for (const Key& k : v) {
    const std::uint64_t d = descending(k.peak);
    for (int p = 0; p < 8; ++p) ++counts[size_t(p)][(d >> (8 * p)) & 255];
  }
  scratch.resize(n);
  for (int p = 0; p < 8; ++p) {
    std::array<std::uint32_t, 256>& c = counts[size_t(p)];
    if (std::any_of(c.begin(), c.end(), [n](std::uint32_t x) { return x == n; })) continue;
    std::uint32_t at = 0;
    for (std::uint32_t& x : c) at += std::exchange(x, at);
    for (const Key& k : v) scratch[c[(descending(k.peak) >> (8 * p)) & 255]++] = k;
    v.swap(scratch);
  }
}

int pow2Ceil(double v) {
  int p = kMinMergedSize;
  while (p < kMaxMergedSize && p < v) p *= 2;
  return p;
}

double smoothstep01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// L's distance to the quad's point nearest it, from L's foot (a, b) in its plane.
double distanceToQuad(const Quad& quad, glm::dvec2 ab, const glm::dvec3& L) {
  const glm::dvec2 near = glm::clamp(ab, 0.0, 1.0);
  return glm::length(L - (quad.origin + near.x * quad.u + near.y * quad.v));
}

}  // namespace

double peakOnQuad(const Light& light, const glm::dvec3& L, const Quad& quad, const SurfaceFrame& f) {
  const double h = glm::dot(f.n, L - f.origin);
  if (!(h > kMinHeight) || !std::isfinite(h)) return 0;
  const double d = glm::length(L - nearestPointOnQuad(quad, L));
  const glm::dvec3 k = light.attenuation;
  const double att = attenuationAt(k, d);
  const double c = maxChannel(light.color);
  if (!(att > 0) || c <= 0) return 0;
  return c * (h / std::max(d, h)) / att;
}

bool footprintRect(const Quad& quad, const glm::dvec3& center, double radius, glm::dvec2& lo,
                   glm::dvec2& hi) {
  const QuadParams qp = quadParams(quad);
  const glm::dvec2 ab = paramsOf(quad, qp, center);
  // |grad a| = sqrt(inverse Gram)_00: a disc of radius r spans a +- r |grad a|.
  const glm::dvec2 r = radius * glm::dvec2(std::sqrt(std::max(qp.inv_gram[0][0], 0.0)),
                                           std::sqrt(std::max(qp.inv_gram[1][1], 0.0)));
  lo = glm::clamp(ab - r, 0.0, 1.0);
  hi = glm::clamp(ab + r, 0.0, 1.0);
  return lo.x < hi.x && lo.y < hi.y;
}

Planner::Planner(const Scene& scene, const PlanDesc& desc) : scene_(scene), desc_(desc), own_(scene) {
  if (desc_.budget <= 0) desc_.budget = kDefaultBudget;
  if (desc_.lights_per_pass <= 0) desc_.lights_per_pass = kMaxMultiLights;
  desc_.lights_per_pass = std::min(desc_.lights_per_pass, kMaxMultiLights);
  if (desc_.reference_lights_per_pass <= 0) desc_.reference_lights_per_pass = kMinReferenceLightsPerPass;
  if (desc_.width <= 0) desc_.width = kDefaultWidth;
  if (desc_.height <= 0) desc_.height = kDefaultHeight;
  if (desc_.merge_budget_bytes == 0) desc_.merge_budget_bytes = kDefaultMergeBudgetBytes;
  if (desc_.merged_texel_bytes <= 0) desc_.merged_texel_bytes = 4;
  if (desc_.error_target <= 0) desc_.error_target = kDefaultErrorTarget;
  if (desc_.lattice_steps <= 0) desc_.lattice_steps = 16;
  if (desc_.merged_texels_per_height <= 0) desc_.merged_texels_per_height = kTexelsPerHeight;
  camera_ = cameraMatrices(scene.camera, desc_.width, desc_.height);
  for (const Surface& s : scene.surfaces) inv_gram_.push_back(quadParams(s.quad).inv_gram);
  tables_ = desc_.method == Method::radial || desc_.method == Method::volume ||
            std::any_of(scene.surfaces.begin(), scene.surfaces.end(), [](const Surface& s) { return !s.planar; });
  for (size_t s = 0; s < scene.surfaces.size(); ++s) {
    const auto& [c, r] = own_.bounds(s);
    out_of_view_.push_back(scene.surfaces[s].planar ? quadOutsideView(camera_, scene.surfaces[s].quad)
                                                    : sphereOutsideView(camera_, c, r));
  }
  // A sphere around every surface's: the Ritter-style grow of the first.
  if (!scene.surfaces.empty()) {
    scene_bounds_ = own_.bounds(0);
    for (size_t s = 0; s < scene.surfaces.size(); ++s) {
      const auto& [c, r] = own_.bounds(s);
      auto& [C, R] = scene_bounds_;
      const double d = glm::length(c - C);
      if (d + r <= R) continue;
      if (d + R <= r) {
        scene_bounds_ = {c, r};
        continue;
      }
      const double grown = 0.5 * (d + r + R);
      C += (c - C) * ((grown - R) / d);
      R = grown;
    }
  }
  // The least albedo anywhere on a material: bilinear filtering stays
  // within its texels (dropPastSaturation).
  for (const Material& m : scene.materials) {
    glm::dvec3 least(1);
    if (m.texture && !m.texture->empty()) {
      least = glm::dvec3(255);
      const std::vector<std::uint8_t>& t = m.texture->rgba;
      for (std::size_t i = 0; i + 3 < t.size(); i += 4)
        least = glm::min(least, glm::dvec3(t[i], t[i + 1], t[i + 2]));
      least /= 255.0;
    }
    least_albedo_.push_back(m.base_color * least);
  }
  refreshLights();
  for (std::vector<double>* v : {&px_, &py_, &pz_, &reach_, &brightest_, &kc_, &kl_, &kq_, &far_tail_})
    v->resize(scene.lights.size());
  near_.resize(scene.lights.size());
  candidates_.reserve(scene.lights.size());
  group_.reserve(scene.lights.size());
  plan_.surfaces.resize(scene.surfaces.size());
  plan_.budget = desc_.budget;
  plan_.lights_per_pass = desc_.lights_per_pass;
  mergedSizes();
}

namespace {
bool sameLight(const Light& a, const Light& b) {
  return a.type == b.type && a.position == b.position && a.direction == b.direction && a.cutoff_deg == b.cutoff_deg &&
         a.exponent == b.exponent && a.color == b.color && a.attenuation == b.attenuation &&
         a.is_static == b.is_static && a.orbit.enabled == b.orbit.enabled && a.orbit.center == b.orbit.center &&
         a.orbit.radius == b.orbit.radius && a.orbit.axis == b.orbit.axis &&
         a.orbit.period_frames == b.orbit.period_frames;
}
}  // namespace

const char* passKindName(PassKind kind) {
  switch (kind) {
    case PassKind::merged: return "merged";
    case PassKind::map: return "map";
    case PassKind::radial: return "radial";
    case PassKind::volume: return "volume";
    case PassKind::pixel: return "pixel";
    case PassKind::batch: return "batch";
  }
  return "map";  // not reached
}

void Planner::refreshLights() {
  const std::vector<Light>& lights = scene_.lights;
  if (lights.size() == lights_seen_.size() &&
      std::equal(lights.begin(), lights.end(), lights_seen_.begin(), sameLight))
    return;
  const bool first = lights_seen_.empty() && atten_.empty();
  ++lights_epoch_;  // what was kept of the lights before is stale (atHeight)
  // A light the app edited is no longer still (see kStillFrames).
  still_since_.resize(lights.size(), -1);
  for (size_t l = 0; l < lights.size(); ++l)
    if (l >= lights_seen_.size() || !sameLight(lights[l], lights_seen_[l])) still_since_[l] = -1;
  atten_.clear(), is_spot_.clear(), is_flagged_still_.clear(), is_still_.clear(), spot_edge_.clear(),
      cookie_error_.clear();
  for (const Light& l : lights) {
    atten_.push_back(l.attenuation);
    const bool spot = l.type == LightType::spot;
    is_spot_.push_back(spot);
    is_flagged_still_.push_back(l.is_static && !l.orbit.enabled);
    is_still_.push_back(is_flagged_still_.back());
    spot_edge_.push_back(spot ? std::pow(std::max(std::cos(glm::radians(l.cutoff_deg)), 0.0), l.exponent) : 0.0);
    // What a cookie's texels miss of its lobe, relative to its peak: it is
    // point-sampled at texel centres d apart (in tan units), and near the
    // axis cos^n ~ 1 - n r^2 / 2 has a laplacian of 2n, so a cell's centre
    // misses n d^2 / 4. An exponent of 128 in a 64-degree cookie of 64
    // texels measured p99.9 16, max 32 (the corpus' seed 63). (The step at
    // its edge, spread over a texel, is a curve of a few pixels that a
    // 99.9th percentile rarely sees: the demo's spot, a step of 30% of its
    // peak, measures p99.9 2.)
    double cookie = 0;
    if (spot && projectable(l)) {
      const int n = desc_.cookie_size > 0 ? desc_.cookie_size : kDefaultCookieSize;
      const double d = std::tan(glm::radians(l.cutoff_deg)) / (cookieEdge(n) * n);
      cookie = std::min(1.0, l.exponent * d * d / 4);
    }
    cookie_error_.push_back(cookie);
  }
  lights_seen_ = lights;
  if (!first) mergedSizes();  // the constructor sizes them once its state is whole
}

double Planner::minMergedHeight(int s, bool moving) const {
  // The lowest height over the surface of any light it would merge, over
  // the light's whole orbit (sampled).
  constexpr int kOrbitSamples = 32;
  const SurfaceFrame& f = own_.surfaceFrame(size_t(s));
  double h_min = std::numeric_limits<double>::infinity();
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    const Light& light = scene_.lights[l];
    if (desc_.method != Method::merged && !moving && !is_still_[l]) continue;
    const int samples = light.orbit.enabled ? kOrbitSamples : 1;
    const double reach = influenceRadius(light, cutoff());
    for (int k = 0; k < samples; ++k) {
      const glm::dvec3 L =
          light.orbit.enabled ? lightPositionAt(light, int(std::lround(k * light.orbit.period_frames / samples)))
                              : light.position;
      const double h = glm::dot(f.n, L - f.origin);
      // As gather takes them: in front, within reach, a spot's cone meeting the quad.
      if (h > kMinHeight && std::isfinite(h) && glm::length(L - centreOf(s)) <= reach + own_.bounds(size_t(s)).second &&
          (light.type != LightType::spot || coneMeetsQuad(light, L, scene_.surfaces[s].quad)))
        h_min = std::min(h_min, h);
    }
  }
  return h_min;
}

void Planner::mergedSizes() {
  // Merged textures follow the surface's on-screen size; the budget keeps
  // the smallest visible ones, so the largest fall back to multi.
  const size_t nS = scene_.surfaces.size();
  merge_ok_.assign(nS, false);
  by_size_.clear();
  moving_sizes_.clear();
  const glm::dvec2 px(desc_.width * 0.5, desc_.height * 0.5);
  for (size_t s = 0; s < nS; ++s) {
    const Quad& q = scene_.surfaces[s].quad;
    if (!scene_.surfaces[s].planar) continue;  // lit per pixel, never merged
    SurfacePlan& sp = plan_.surfaces[s];
    if (out_of_view_[s]) {
      // Takes no lights (gather), so no merge, and none of the budget: a
      // wall behind the eye crosses no camera plane, but its corners are
      // all behind it, and it used to be sized as one that does.
      sp.merged_width = sp.merged_height = 0;
      continue;
    }
    const glm::dvec3 corners[4] = {q.origin, q.origin + q.u, q.origin + q.u + q.v, q.origin + q.v};
    glm::dvec2 p[4] = {};
    bool behind = false;
    for (int i = 0; i < 4; ++i) {
      const glm::dvec4 c = camera_.view_proj * glm::dvec4(corners[i], 1);
      if (c.w <= 1e-9) {
        behind = true;
        continue;
      }
      p[i] = (glm::dvec2(c) / c.w + 1.0) * px;
    }
    if (behind) {
      // Crossing the camera plane: as large as it can be.
      sp.merged_width = sp.merged_height = kMaxMergedSize + 2;
    } else {
      // What a merged texture holds and how many texels (see SurfacePlan).
      const double eu = std::max(glm::length(p[1] - p[0]), glm::length(p[2] - p[3]));
      const double ev = std::max(glm::length(p[3] - p[0]), glm::length(p[2] - p[1]));
      const Surface& surface = scene_.surfaces[s];
      const Material& mat = scene_.materials[surface.material];
      const glm::dvec2 scale = surface.uv_scale;
      const auto whole = [](double v) { return v >= 1 && std::abs(v - std::round(v)) < 1e-9; };
      sp.merged_albedo = false;
      // Aligned texels only while they are not much finer than the screen;
      // a distant textured surface merges E at its on-screen size instead.
      const double tw = mat.texture ? mat.texture->width * scale.x : 0;
      const double th = mat.texture ? mat.texture->height * scale.y : 0;
      // A mesh piece's uv need not follow (a, b): its merges hold E.
      if (mat.texture && !surface.mesh && whole(scale.x) && whole(scale.y) && tw <= kMaxMergedSize && th <= kMaxMergedSize &&
          tw <= kAlignedTexelsPerPixel * eu && th <= kAlignedTexelsPerPixel * ev) {
        // One texel per albedo texel, centres aligned: bilinear of the merge
        // is bilinear of the albedo times (smooth) E.
        sp.merged_albedo = true;
        sp.merged_width = int(mat.texture->width * std::round(scale.x)) + 2;
        sp.merged_height = int(mat.texture->height * std::round(scale.y)) + 2;
      } else {
        // E is smooth on the scale of the lights' heights h: a texel of
        // h / kTexelsPerHeight, never finer than the screen.
        const double texel = minMergedHeight(int(s), false) / desc_.merged_texels_per_height;
        sp.merged_albedo = !mat.texture;  // base colour x E: still one fetch
        sp.merged_width = pow2Ceil(std::min(eu, glm::length(q.u) / texel)) + 2;
        sp.merged_height = pow2Ceil(std::min(ev, glm::length(q.v) / texel)) + 2;
        // auto: a surface that no still light reaches may merge its moving
        // ones, redone each frame where that costs less than their passes
        // (choose). Sized by their heights, after the still lights' merges
        // have taken the budget.
        if (desc_.method == Method::automatic && std::isinf(texel)) {
          const double h = minMergedHeight(int(s), true);
          if (std::isfinite(h))
            moving_sizes_.push_back({int(s), pow2Ceil(std::min(eu, glm::length(q.u) / (h / desc_.merged_texels_per_height))) + 2,
                                     pow2Ceil(std::min(ev, glm::length(q.v) / (h / desc_.merged_texels_per_height))) + 2});
        }
      }
    }
    by_size_.push_back(int(s));
  }
  auto bytes = [&](int s) { return mergedBytes(plan_.surfaces[s]); };
  std::stable_sort(by_size_.begin(), by_size_.end(), [&](int a, int b) { return bytes(a) < bytes(b); });
  // The budget holds the textures and the 8-bit merges' shared render
  // target (as wide and as high as the largest of them).
  std::size_t total = 0;
  int scratch_w = 0, scratch_h = 0;
  for (int s : by_size_) {
    if (s < int(forbidden_.size()) && forbidden_[s]) continue;  // its texture could not be made
    const SurfacePlan& sp = plan_.surfaces[s];
    const int w = mergedInScratch(sp) ? std::max(scratch_w, sp.merged_width) : scratch_w;
    const int h = mergedInScratch(sp) ? std::max(scratch_h, sp.merged_height) : scratch_h;
    if (total + bytes(s) + std::size_t(w) * h * 4 > desc_.merge_budget_bytes) break;
    total += bytes(s);
    scratch_w = w, scratch_h = h;
    merge_ok_[s] = true;
  }
  // Then the moving lights' merges, smallest first, in what is left.
  std::stable_sort(moving_sizes_.begin(), moving_sizes_.end(),
                   [](const MovingSize& a, const MovingSize& b) { return a.width * a.height < b.width * b.height; });
  for (const MovingSize& m : moving_sizes_) {
    if (m.surface < int(forbidden_.size()) && forbidden_[m.surface]) continue;
    SurfacePlan& sp = plan_.surfaces[m.surface];
    SurfacePlan sized = sp;
    sized.merged_width = m.width, sized.merged_height = m.height;
    const int w = mergedInScratch(sized) ? std::max(scratch_w, m.width) : scratch_w;
    const int h = mergedInScratch(sized) ? std::max(scratch_h, m.height) : scratch_h;
    const std::size_t before = merge_ok_[m.surface] ? bytes(m.surface) : 0;
    if (total - before + mergedBytes(sized) + std::size_t(w) * h * 4 > desc_.merge_budget_bytes) break;
    total += mergedBytes(sized) - before;
    scratch_w = w, scratch_h = h;
    sp.merged_width = m.width, sp.merged_height = m.height;
    merge_ok_[m.surface] = true;
  }
}

const Plan& Planner::update(int frame) {
  own_.update(frame);
  return update(own_);
}

const Plan& Planner::update(const SceneFrame& now) {
  begin(now);
  for (size_t s = 0; s < scene_.surfaces.size(); ++s) planSurface(int(s));
  return finish();
}

const std::vector<Planner::Candidate>& Planner::gatherOnly(int s) {
  SurfaceWork w = beginSurface(s);
  gather(w, false);  // modulate and accumulate draw every light they gather
  return candidates_;
}

void Planner::begin(const SceneFrame& now) {
  now_ = &now;
  ++frame_count_;
  at_height_.resize(scene_.lights.size());
  meet_memo_.resize(scene_.surfaces.size());
  refreshLights();
  plan_.frame = now.frame();
  plan_.passes.clear();
  plan_.tiles.clear();
  plan_.lights.clear();
  plan_.faded.clear();
  plan_.totals = {};
  plan_.light_extent.assign(scene_.lights.size(), 0.0);
  noteStillLights(now);
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    const glm::dvec3& position = now.position(l);
    px_[l] = position.x, py_[l] = position.y, pz_[l] = position.z;
    reach_[l] = now.reach(l), brightest_[l] = now.brightest(l);
    kc_[l] = atten_[l].x, kl_[l] = atten_[l].y, kq_[l] = atten_[l].z;
    // A table spans r in [0, 1] of R: R no longer than the light's farthest
    // surface keeps its texels where the light lands (the falloff is
    // steepest near the light, and a reach of 25 over a scene of 3 would
    // leave it a few texels). Rounded (radialExtent) so moving lights reuse
    // a few tables.
    // Only tables and volumes read it (a log2 and an exp2 a light and frame
    // over 20 000 lights on a floor were a fiftieth of the planner's time).
    // (auto sets it where a plane takes tables: tablesCostLess.)
    if (tables_) plan_.light_extent[l] = tableExtent(l);
  }
}

double Planner::tableExtent(std::size_t l) const {
  const double to_far = glm::length(now_->position(l) - scene_bounds_.first) + scene_bounds_.second;
  return radialExtent(std::min(now_->reach(l), to_far));
}

void Planner::noteStillLights(const SceneFrame& now) {
  // A light at the same place (and unedited) since kStillFrames frames ago
  // is still: auto merges it as a static one, until it moves or is edited.
  const int frame = now.frame();
  bool changed = false;
  still_position_.resize(scene_.lights.size(), glm::dvec3(std::numeric_limits<double>::quiet_NaN()));
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    const glm::dvec3& p = now.position(l);
    if (still_since_[l] < 0 || p != still_position_[l] || frame < still_since_[l]) {
      still_since_[l] = frame;
      still_position_[l] = p;
    }
    const bool still = is_flagged_still_[l] || frame - still_since_[l] >= kStillFrames;
    changed = changed || still != bool(is_still_[l]);
    is_still_[l] = still;
  }
  // Merged textures are sized by their lights' heights.
  if (changed) mergedSizes();
}

const Plan& Planner::finish() {
  int scratch_w = 0, scratch_h = 0;
  for (const SurfacePlan& sp : plan_.surfaces) {
    plan_.totals.passes += sp.pass_count;
    plan_.totals.faded += sp.faded_count;
    plan_.totals.saturated += sp.saturated;
    plan_.totals.tiles += sp.tile_count;
    plan_.totals.white += sp.white;
    for (int t = sp.first_tile; t < sp.first_tile + sp.tile_count; ++t) plan_.totals.white += plan_.tiles[t].white;
    for (int i = sp.first_pass; i < sp.first_pass + sp.pass_count; ++i)
      if (plan_.passes[i].kind == PassKind::batch) plan_.totals.batched += plan_.passes[i].count;
    plan_.totals.max_error_bound = std::max(plan_.totals.max_error_bound, sp.error_bound);
    if (sp.kind == PassKind::merged) {
      ++plan_.totals.merged_surfaces;
      plan_.totals.merged_bytes += mergedBytes(sp);
      if (mergedInScratch(sp)) {
        scratch_w = std::max(scratch_w, sp.merged_width);
        scratch_h = std::max(scratch_h, sp.merged_height);
      }
    }
  }
  plan_.totals.merged_bytes += std::size_t(scratch_w) * scratch_h * 4;
  plan_.totals.lights_planned = int(plan_.lights.size());
  return plan_;
}

double Planner::passesCost(int lights, int per_pass, bool pixel, double fragments, double area, bool first) const {
  // Full passes of per_pass lights, then the rest in one, each over its
  // lights' footprints (about k x area of the surface's `fragments`), priced
  // by the cost profile (docs/planner.md, "Costs"). The first pass of a
  // surface without a merge is its base when it covers kFoldArea (drawn
  // over all of it, not blended); else an ambient pass comes first. Closed
  // form: this runs per surface and frame.
  const CostProfile& c = desc_.costs;
  return passesCostAt(lights, per_pass, pixel ? c.pixel_fragment_ns : 0.0, pixel ? c.pixel_light_ns : c.fetch_ns,
                      fragments, area, first);
}

double Planner::passesCostAt(int lights, int per_pass, double extra, double per_light, double fragments, double area,
                             bool first) const {
  if (lights <= 0) return 0;
  const CostProfile& c = desc_.costs;
  const double pass = (c.pass_us + c.draw_us) * 1e3;
  const int full = lights / per_pass, rest = lights % per_pass;
  const auto one = [&](int k) { return pass + std::min(1.0, k * area) * fragments * (c.blend_ns + extra + per_light * k); };
  double cost = full * one(per_pass) + (rest > 0 ? one(rest) : 0.0);
  if (first) {
    const int k = full > 0 ? per_pass : rest;
    const double f = std::min(1.0, k * area);
    cost += f >= kFoldArea ? fragments * ((c.fragment_ns + extra + per_light * k) - f * (c.blend_ns + extra + per_light * k))
                           : c.draw_us * 1e3 + fragments * c.fragment_ns;
  }
  return cost;
}

int packedPasses(int spots, int points, int slots) {
  if (spots + points <= 0) return 0;
  const int per = std::min(slots / 2, kMaxSpotsPerPass);
  const int by_spots = per > 0 ? (spots + per - 1) / per : (spots > 0 ? 1 << 20 : 0);
  return std::max(by_spots, (2 * spots + points + slots - 1) / slots);
}

PassKind Planner::curvedPass(int l, double d_lo, double d_hi, double albedo, double peak, double& error,
                             double& radial_error, bool volumes) const {
  // Tables and volumes need a finite reach (they span it) and, for spots, a
  // cone a cookie can hold.
  error = 0;
  const Light& light = scene_.lights[l];
  const double R = plan_.light_extent[l];
  if (!desc_.shapes || !std::isfinite(R) || !(R > 0) || (is_spot_[l] && (!projectable(light) || desc_.lights_per_pass < 2)))
    return PassKind::pixel;
  const int table = desc_.table_size > 0 ? desc_.table_size : kDefaultTableSize;
  const int volume = desc_.volume_size > 0 ? desc_.volume_size : kDefaultVolumeSize;
  const double c = now_->brightest(size_t(l));
  // Without half-float textures, tables and volumes are 8-bit: they step by
  // colour / A / 255 (A: see radialScale), half a level of rounding at
  // albedo x colour / A <= 2; brighter (most lights with a small kc), the
  // steps would show (27 levels for kc = 0 in the stability table), so such
  // lights go per pixel. (Luminance + alpha pairs do not give 16 bits:
  // llvmpipe returns each filtered channel at 8 bits, 9 levels off.)
  const double top = c / radialScale(atten_[l], R, table) * albedo;
  if (desc_.l8_maps && (tooBrightForL8Map(peak, albedo) || tooBrightForL8Map(top, 1.0))) return PassKind::pixel;
  // Their colour uniform (colour / A) is mediump, as the maps' is (see
  // kMaxMapColor): a light of kc = 0.0017, c = 122 was black on a bunny
  // (the corpus' seed 1000717: auto p99.9 211).
  if (c / radialScale(atten_[l], R, table) > kMaxMapColor ||
      c / radialScale(atten_[l], volumeExtent(R, volume), volume) > kMaxMapColor)
    return PassKind::pixel;
  const double target = desc_.error_target / (255.0 * std::max(albedo, 1e-3));  // irradiance
  radial_error = c * radialTableError(atten_[l], R, table, d_lo, std::min(d_hi, R));
  if (volumes && desc_.volumes && desc_.method != Method::radial) {
    const double e = c * volumeError(atten_[l], volumeExtent(R, volume), volume, d_lo, std::min(d_hi, R));
    if (desc_.method == Method::volume || e <= 0.5 * target) {
      error = e;
      return PassKind::volume;
    }
  }
  error = radial_error;
  if (desc_.method == Method::automatic && error > target) return PassKind::pixel;
  return PassKind::radial;
}

PassKind Planner::planePass(int l, const Quad& quad, double d_lo, double albedo, double peak, double& error,
                            double& radial_error) const {
  const glm::dvec3& L = now_->position(size_t(l));
  double far = 0;
  for (const glm::dvec3& corner : {quad.origin, quad.origin + quad.u, quad.origin + quad.v, quad.origin + quad.u + quad.v})
    far = std::max(far, glm::length(L - corner));
  // auto takes tables on a plane, not volumes: their estimate missed a
  // wall by 10 levels where it said 1 (the corpus' seed 49 on softpipe's
  // profile; its tables measured 1).
  return curvedPass(l, d_lo, far, albedo, peak, error, radial_error, desc_.method != Method::automatic);
}

double Planner::tablesCost(int slots, int lights, int spots, double fragments) const {
  // Per slot: a spot's two are its table and its cookie. Unclipped: each
  // pass covers the surface.
  if (slots <= 0) return 0;
  const CostProfile& cost = desc_.costs;
  const double slot_ns = (cost.radial_light_ns * lights + cost.dependent_fetch_ns * spots) / slots;
  return passesCostAt(slots, std::min(desc_.lights_per_pass, kMaxRadialSlots), cost.radial_fragment_ns, slot_ns,
                      fragments, 1.0, true);
}

bool Planner::tablesCostLess(const SurfaceWork& w, double planned) {
  // Only beside a light the maps cannot draw (per pixel): a driver whose
  // fragments are dear may draw its long tail from a table at half the
  // cost of its merge redone each frame (softpipe, lm_long_tail), where
  // llvmpipe's is cheapest merged. Every light takes a table, or none does.
  if (!desc_.shapes) return false;
  bool any_pixel = false;
  int slots = 0, spots = 0;
  for (const Candidate& c : candidates_) {
    // A spot per pixel is so for its cookie (one that misses its lobe, or a
    // cone none holds), which a table's pass would draw it with too: the
    // tables' estimate does not count a cookie's miss (an exponent of 128
    // drew a wall 20 levels off, the corpus' seed 22 on softpipe's profile).
    // So the spots left are map spots, of two slots (c.spot).
    const bool pixel = c.pass == PassKind::pixel;
    if (pixel && is_spot_[size_t(c.light)]) return false;
    any_pixel = any_pixel || pixel;
    slots += pixel ? 1 : c.slots(), spots += c.spot;
  }
  if (!any_pixel) return false;
  const int per_pass = std::min(desc_.lights_per_pass, kMaxRadialSlots);
  // By a margin: their keys are calibrated on one floor, and on llvmpipe
  // lm_long_tail's table measured 17% dearer than per pixel, where they
  // price within 2% (docs/planner.md, "Tables on a plane").
  if ((slots + per_pass - 1) / per_pass > desc_.budget ||
      !(tablesCost(slots, int(candidates_.size()), spots, w.fragments) < kTablesMargin * planned))
    return false;
  // Then whether each light's table holds it within the target (its
  // extent, which the check reads, set for it where none was).
  const Quad& quad = scene_.surfaces[w.s].quad;
  set_extents_.clear();
  for (const Candidate& c : candidates_) {
    double& R = plan_.light_extent[size_t(c.light)];
    if (R == 0) R = tableExtent(size_t(c.light)), set_extents_.push_back(c.light);
    const double d = distanceToQuad(quad, c.ab, now_->position(size_t(c.light)));  // as gatherPlanar's
    double error = 0, radial_error = 0;
    if (planePass(c.light, quad, d, w.albedo, c.peak, error, radial_error) == PassKind::pixel) {
      for (int l : set_extents_) plan_.light_extent[size_t(l)] = 0;  // as it was: no table reads it
      return false;
    }
  }
  return true;
}

Planner::AtHeight& Planner::atHeight(int l, double h) {
  AtHeight& a = at_height_[size_t(l)];
  if (a.epoch != lights_epoch_ || a.h != h) {
    a.epoch = lights_epoch_, a.h = h, a.placed = false;
    a.plane_reach = planeReach(atten_[l], now_->brightest(size_t(l)), h, cutoff());
  }
  return a;
}

bool Planner::mapCanDrawPair(int s, int l, const glm::dvec3& albedo, double& fit_error) {
  std::vector<MapCheck>& last = map_checks_[size_t(s)];
  // While the lights asked are last time's, one by one, each check is
  // updated where it is. At the first that is not, those asked so far go
  // to map_checks_next_, and so does every check after them: copied in
  // place from last frame's, else made fresh (not made, then overwritten:
  // that was a tenth of this function over 20 000 lights).
  if (map_checks_in_place_ && !(map_check_at_ < last.size() && last[map_check_at_].light == l)) {
    map_checks_in_place_ = false;
    map_checks_next_.assign(last.begin(), last.begin() + std::ptrdiff_t(map_check_at_));
  }
  if (!map_checks_in_place_)
    while (map_check_at_ < last.size() && last[map_check_at_].light < l) ++map_check_at_;
  MapCheck& m = map_checks_in_place_ ? last[map_check_at_++]
                : map_check_at_ < last.size() && last[map_check_at_].light == l
                    ? map_checks_next_.emplace_back(last[map_check_at_])
                    : map_checks_next_.emplace_back();
  m.light = l;
  const Light& light = scene_.lights[l];
  // Its extent depends on where the light stands over the plane, not only
  // its height: keyed by the position.
  const bool same_light = m.color == light.color && m.k == light.attenuation;
  if (same_light && m.position == now_->position(size_t(l))) {
    fit_error = m.fit_error;
    return m.ok;
  }
  m.position = now_->position(size_t(l)), m.color = light.color, m.k = light.attenuation;
  const LightOnSurface p = placementOn(s, l);
  const int size = desc_.map_size > 0 ? desc_.map_size : 128;
  const double max_u = desc_.map_max_u > 0 ? desc_.map_max_u : 256;
  // Whether its map can draw it is checked at the extent rounded up to a
  // step of 2^(1/8) (within max_u): a wider extent only coarsens the map's
  // texels and lengthens the fit, so what passes there passes at the
  // light's own extent (its fit left-over within a tenth of a level:
  // LightMath.AMapThatDrawsAWiderExtentDrawsTheNarrowerOne), and a light
  // over a tiled floor asks the same few questions of every tile
  // (map_memo_). Whether the renderer's maps hold it is asked at its own
  // extent, every time: that is the map the renderer will look up, and
  // the answer follows what the map budget holds by then.
  const double checked_u = checkedU(p);
  if (!(same_light && m.h == p.h && m.checked_u == checked_u && m.dim == p.dim && m.albedo == albedo)) {
    const MapMemo& memo =
        mapMemo({l, p.h, checked_u, p.dim, albedo, light.color, light.attenuation, seenDim(s, 1) == 0}, p, size, max_u);
    m.h = p.h, m.checked_u = checked_u, m.dim = p.dim, m.albedo = albedo;
    m.memo_ok = memo.ok, m.memo_fit_error = memo.fit_error;
  }
  m.fit_error = m.memo_fit_error;
  m.ok = m.memo_ok && (!desc_.map_admits || desc_.map_admits(p.mix, p.needed_u, p.brightness * albedo, p.dim));
  fit_error = m.fit_error;
  return m.ok;
}

LightOnSurface Planner::placementOn(int s, int l) {
  // The renderer's own placement (placeLight, from the same height terms),
  // so both decide on the same extent.
  const SurfaceFrame& f = own_.surfaceFrame(size_t(s));
  const glm::dvec3& L = now_->position(size_t(l));
  AtHeight& at = atHeight(l, glm::dot(f.n, L - f.origin));
  if (!at.placed) at.at = lightAtHeight(scene_.lights[size_t(l)], at.h, cutoff()), at.placed = true;
  return placeLight(scene_.surfaces[size_t(s)], f, at.at, L);
}

double Planner::seenDim(int s, double dim) const {
  // A texture's texels dim its albedo anywhere down to 0: nothing white
  // hides (seenFitError).
  return scene_.materials[scene_.surfaces[size_t(s)].material].texture ? 0.0 : dim;
}

double Planner::checkedU(const LightOnSurface& p) const {
  const double max_u = desc_.map_max_u > 0 ? desc_.map_max_u : 256;
  return p.needed_u > 0 && p.needed_u <= max_u ? std::min(eighthOctaveCeil(p.needed_u), max_u) : p.needed_u;
}

const Planner::MapMemo& Planner::mapMemo(const MapInputs& in, const LightOnSurface& p, int size, double max_u) {
  const int l = in.light;
  const double checked_u = in.needed_u;
  const glm::dvec3& albedo = in.albedo;
  // A few entries a light (128 bytes each): 0.5 MiB to 8 MiB.
  if (map_memo_.empty()) map_memo_.resize(std::clamp<std::size_t>(std::bit_ceil(4 * scene_.lights.size()), 4096, 65536));
  const std::size_t mask = map_memo_.size() - 1;
  std::uint64_t key = std::uint64_t(l) * 0x9e3779b97f4a7c15ull;
  for (double v : {p.h, checked_u, albedo.x, albedo.y, albedo.z}) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    key = (key ^ bits) * 0x100000001b3ull;
  }
  // A multiply carries a difference only upwards: u and 2 u (exponent bits)
  // would share the low bits. MurmurHash3's finaliser mixes them down.
  key ^= key >> 33, key *= 0xff51afd7ed558ccdull, key ^= key >> 33, key *= 0xc4ceb9fe1a85ec53ull, key ^= key >> 33;
  // Two ways a set: a key that meets another in its slot (a few in 20 000
  // lights over 65 536 entries) evicts the one used least lately, not
  // each other every frame.
  MapMemo* set = &map_memo_[key & mask & ~std::size_t(1)];
  MapMemo& memo = set[0].in == in ? set[0] : set[1].in == in ? set[1] : set[0].used <= set[1].used ? set[0] : set[1];
  memo.used = frame_count_;
  if (!(memo.in == in)) {
    memo.in = in;
    memo.fit_error = 0;
    memo.ok = maxChannel(p.brightness) <= kMaxMapColor &&
              mapCanDrawAtEither(p.mix, checked_u, p.brightness * albedo, size, fineSize(size), max_u,
                         mapPixelLevels(),
                         latticeSteps(), nullptr, p.dim, &memo.fit_error, in.textured ? 0.0 : p.dim);
  }
  return memo;
}

double Planner::tailPast(int l, double d) const {
  return std::min(cutoff(), now_->brightest(size_t(l)) / std::max(d0For(atten_[l], std::max(d, 0.0)), 1e-12));
}

float Planner::SurfaceWork::weightOf(double peak) const {
  // A continuous function of continuously moving peaks, so nothing pops.
  return threshold > 0 ? float(smoothstep01((peak / threshold - 1) / kFadeBand)) : 1.f;
}

void Planner::planSurface(int s) {
  SurfaceWork w = beginSurface(s);
  gather(w);
  footprints(w);
  rank(w);
  w.tiling = tilesWanted(w);
  choose(w);
  if (w.as_radial) {
    // Gathered again as a curved piece, as the radial method gathers a
    // plane; the maps' memo of its lights kept for the next frame's gather.
    std::vector<MapCheck> kept;
    std::swap(kept, map_checks_[size_t(s)]);
    w = beginSurface(s);
    w.curved = true;
    gather(w);
    footprints(w);
    rank(w);
    choose(w);
    std::swap(kept, map_checks_[size_t(s)]);
  }
  if (w.tiling) {
    tile(w);
    if (!batchable(w)) {
      planTiles(w);
      return;
    }
    // Tiles and a batch both (docs/planner.md, "Batches"). The batch where
    // the tiles fade more lights (the estimates leave fades out), or where
    // only it meets the target, or both do and it costs less, or neither
    // does and it misses less (as much: costs less). The tiles' cost is their passes' own;
    // tileCost's estimate of them overpriced folded passes. The batch is
    // planned first: it is cheap to plan again where it wins.
    const SurfacePlan before = plan_.surfaces[w.s];
    const std::size_t passes = plan_.passes.size(), lights = plan_.lights.size(), tiles = plan_.tiles.size(),
                      faded = plan_.faded.size();
    const auto rollBack = [&] {
      plan_.passes.resize(passes), plan_.lights.resize(lights), plan_.tiles.resize(tiles), plan_.faded.resize(faded);
      plan_.surfaces[w.s] = before;
    };
    batch(w);
    const SurfacePlan batched = plan_.surfaces[w.s];
    const double batch_cost = batchCost() + plannedCost(w, int(passes));
    rollBack();
    planTiles(w);
    const SurfacePlan& tiled = plan_.surfaces[w.s];
    const double target = desc_.error_target;
    const bool tiles_fade = tiled.faded_count > batched.faded_count;
    const bool tiles_meet = tiled.estimated_error <= target && tiled.faded_count == 0;
    const bool batch_meets = batched.estimated_error <= target && batched.faded_count == 0;
    const auto cheaper = [&] { return batch_cost < plannedCost(w, int(passes)); };
    const bool take =
        tiles_fade || (batch_meets ? !tiles_meet || cheaper()
                                   : !tiles_meet && (batched.estimated_error < tiled.estimated_error ||
                                                     (batched.estimated_error == tiled.estimated_error && cheaper())));
    if (!take) return;
    rollBack();
    batch(w);
    return;
  }
  fade(w);
  estimate(w);
  pack(w);
}

Planner::SurfaceWork Planner::beginSurface(int s) {
  SurfaceWork w;
  w.s = s;
  const Surface& surface = scene_.surfaces[s];
  w.base_color = scene_.materials[surface.material].base_color;
  w.albedo = maxChannel(w.base_color);
  const Quad& quad = surface.quad;
  const QuadParams qp{inv_gram_[s]};
  w.radius_scale = glm::dvec2(std::sqrt(std::max(qp.inv_gram[0][0], 0.0)), std::sqrt(std::max(qp.inv_gram[1][1], 0.0)));
  SurfacePlan& sp = plan_.surfaces[s];
  sp.first_pass = int(plan_.passes.size());
  sp.first_faded = int(plan_.faded.size());
  sp.first_tile = int(plan_.tiles.size());
  sp.pass_count = sp.faded_count = sp.reaching = sp.tile_count = sp.saturated = 0;
  sp.white = false;
  // radial and volume light planar surfaces as they do curved ones.
  w.curved = !surface.planar || desc_.method == Method::radial || desc_.method == Method::volume;
  // Its pixels at most (auto's costs): its window box, or the window.
  w.in_front = windowBox(quad, glm::dvec2(0), glm::dvec2(1), w.window);
  w.fragments = w.in_front ? w.window.area() : double(desc_.width) * desc_.height;
  // The merge's texel spacing (for merged lights' filtering error).
  w.merge_texel = std::max(glm::length(quad.u) / std::max(sp.merged_width - 2, 1),
                           glm::length(quad.v) / std::max(sp.merged_height - 2, 1));
  return w;
}

// Gather: the lights whose reach meets the surface and that face it, each
// a candidate with its peak, footprint centre and the pass its maps, shapes
// or the device allow; the tails the reach cuts off, summed.
void Planner::gather(SurfaceWork& w, bool drop_saturated) {
  const int s = w.s;
  const Surface& surface = scene_.surfaces[s];
  const Quad& quad = surface.quad;
  const bool curved = w.curved;
  double& left_out = w.left_out;  // irradiance the plan leaves out, at most
  int& below_cutoff = w.below_cutoff;
  double& tails = w.tails;
  // Gather: lights in front of the plane whose influence sphere meets the quad.
  candidates_.clear();
  // A surface the view cannot show takes none: its passes would all be
  // clipped away, and planning them is most of a planner's frame in a
  // large scene (docs/planner.md, "Surfaces out of view").
  if (out_of_view_[size_t(s)]) {
    plan_.surfaces[s].saturated = 0;
    return;
  }
  const glm::dvec3 centre = own_.bounds(size_t(s)).first;
  const double bound_radius = own_.bounds(size_t(s)).second;
  // Past its reach from the quad's bounding sphere a light is below the
  // cut-off everywhere on the quad (at most eps; counted, facing or not).
  // This test rejects most pairs, so it runs first over packed arrays.
  const size_t nL = scene_.lights.size();
  int near_count = 0;
  // The tails the plan cuts off, summed (irradiance): what a light past its
  // reach still gives at the quad's nearest point (below eps), and the cut
  // tails of those that reach it (summed over a grid, below). Many lights
  // just past their reach add up to a near-constant offset over a wall,
  // which no pass brings back: the estimate has to say so.
  const double eps = cutoff();
  // Branch-free over packed arrays (std::min and std::max as selects), so
  // that it runs in vector lanes; the tails are summed after it, in the
  // lights' order.
  const double cx = centre.x, cy = centre.y, cz = centre.z;
  const double* px = px_.data(), *py = py_.data(), *pz = pz_.data(), *reach = reach_.data(), *bright = brightest_.data();
  const double *kc = kc_.data(), *kl = kl_.data(), *kq = kq_.data();
  double* far_tail = far_tail_.data();
  for (size_t l = 0; l < nL; ++l) {
    const double dx = px[l] - cx, dy = py[l] - cy, dz = pz[l] - cz;
    const double limit = reach[l] + bound_radius;
    const double d2 = dx * dx + dy * dy + dz * dz;
    // tailPast at the bounds' nearest point, inline: this loop runs for
    // every (surface, light). -1: near.
    const double d = std::sqrt(d2) - bound_radius;
    const double att = kc[l] + kl[l] * d + kq[l] * d * d;
    const double tail = bright[l] / (att < 1e-12 ? 1e-12 : att);
    far_tail[l] = d2 <= limit * limit ? -1.0 : (tail < eps ? tail : eps);
  }
  // Four partial sums: one chain of adds, a light after another, was a
  // tenth of the planner's frame over 1000 surfaces and 64 lights.
  double part[4] = {0, 0, 0, 0};
  for (size_t l = 0; l < nL; ++l) {
    const bool near = far_tail[l] < 0;
    near_[l] = near;
    near_count += near;
    part[l & 3] += near ? 0.0 : far_tail[l];
  }
  tails += (part[0] + part[1]) + (part[2] + part[3]);
  below_cutoff += int(nL) - near_count;
  map_checks_.resize(scene_.surfaces.size());
  map_checks_next_.clear();
  map_check_at_ = 0;
  map_checks_in_place_ = true;
  for (size_t l = 0; l < nL; ++l) {
    if (!near_[l]) continue;
    // A spot whose cone misses the surface's bounds lights none of it: no
    // pass, and nothing left out.
    if (is_spot_[l] && (!coneMeetsSphere(scene_.lights[l], now_->position(size_t(l)), centre, bound_radius) ||
                        (!curved && !coneMeetsQuad(scene_.lights[l], now_->position(size_t(l)), quad))))
      continue;
    if (!surface.planar)
      gatherCurved(l, w);
    else
      gatherPlanar(l, w);
  }
  if (map_checks_in_place_)
    map_checks_[size_t(s)].resize(map_check_at_);  // past the last light asked: those not asked now
  else
    std::swap(map_checks_[size_t(s)], map_checks_next_);
  if (drop_saturated) dropPastSaturation(w);
  cutTails(w);
  // One kind of pass a curved piece: volumes only where all of its lights
  // may take them (a second kind would cost a pass).
  if (curved && desc_.method != Method::volume &&
      std::any_of(candidates_.begin(), candidates_.end(), [](const Candidate& c) { return c.pass == PassKind::radial; }))
    for (Candidate& c : candidates_)
      if (c.pass == PassKind::volume) c.pass = PassKind::radial, c.shape_error = c.radial_error;
  // Each light past its reach, and each tail past the cut-off: eps at most.
  left_out += cutoff() * double(below_cutoff + int(candidates_.size()));
}

// A curved piece: every light near its bounding sphere, its peak as if head
// on at the sphere's nearest point.
void Planner::gatherCurved(std::size_t l, SurfaceWork& w) {
  const glm::dvec3 centre = own_.bounds(size_t(w.s)).first;
  const double bound_radius = own_.bounds(size_t(w.s)).second;
  const double surface_albedo = w.albedo;
  double& tails = w.tails;
  // A curved piece: every light near its bounding sphere, its peak as if
  // head on at the sphere's nearest point (a light inside it: at a
  // thousandth of its distance to the centre, so that peaks still rank).
  const double dc = glm::length(now_->position(size_t(l)) - centre);
  const double d = std::max(dc - bound_radius, 1e-3 * dc);
  const glm::dvec3& k = atten_[l];
  const double att = attenuationAt(k, d);
  if (now_->brightest(size_t(l)) <= 0) return;
  Candidate& cand = candidates_.emplace_back();
  cand.light = int(l);
  cand.peak = now_->brightest(size_t(l)) / std::max(att, 1e-12);
  cand.curved = true;
  tails += cutoff();  // cut somewhere on the piece, at most eps
  cand.pass = curvedPass(int(l), std::max(dc - bound_radius, 0.0), dc + bound_radius, surface_albedo,
                           cand.peak, cand.shape_error, cand.radial_error);
  cand.spot = is_spot_[l] && cand.pass != PassKind::pixel;
}

// A planar surface: a light that faces it and reaches it.
void Planner::gatherPlanar(std::size_t l, SurfaceWork& w) {
  const int s = w.s;
  const Surface& surface = scene_.surfaces[s];
  const glm::dvec3& base_color = w.base_color;
  const double surface_albedo = w.albedo;
  const Quad& quad = surface.quad;
  const SurfaceFrame& f = own_.surfaceFrame(size_t(s));
  const QuadParams qp{inv_gram_[s]};
  const bool curved = w.curved;
  const double merge_texel = w.merge_texel;
  int& below_cutoff = w.below_cutoff;
  double& tails = w.tails;
  const int K = desc_.lights_per_pass;
  const glm::dvec3& L = now_->position(size_t(l));
  const double h = glm::dot(f.n, L - f.origin);
  if (!(h > kMinHeight) || !std::isfinite(h)) return;  // faces away: lights nothing
  // On the plane n.l = h / d dims it further: a low light's footprint is
  // far inside its influence sphere's cut (docs/planner.md, "Footprints").
  // Its passes are clipped there and it reaches the quad only if its
  // nearest point is inside (d att(d) grows with d).
  const double reach = std::min(now_->reach(size_t(l)), atHeight(int(l), h).plane_reach);
  const glm::dvec2 ab = paramsOf(quad, qp, L);
  const double d = distanceToQuad(quad, ab, L);
  if (!(d <= reach)) {
    ++below_cutoff;
    tails += tailPast(int(l), d) * std::min(1.0, h / d);
    return;
  }
  const glm::dvec3& k = atten_[l];
  const double att = attenuationAt(k, d);
  const double c = now_->brightest(size_t(l));
  if (!(att > 0) || c <= 0) return;
  const double peak = c * (h / std::max(d, h)) / att;
  Candidate& cand = candidates_.emplace_back();
  cand.light = int(l);
  cand.peak = peak;
  cand.ab = ab;
  cand.h = h;
  cand.reach = reach;
  // A spot's lobe bends its light most where its axis meets the plane:
  // counted where that is on the quad.
  double lobe = 0;
  if (is_spot_[l]) {
    const glm::dvec3 D = glm::normalize(scene_.lights[l].direction);
    const double down = -glm::dot(D, f.n);
    if (down > 0) {
      const glm::dvec2 hit = paramsOf(quad, qp, L + (h / down) * D);
      if (hit.x >= 0 && hit.x <= 1 && hit.y >= 0 && hit.y <= 1) lobe = 0.5 * scene_.lights[l].exponent;
    }
  }
  cand.merge_error = mergedTexelLevels(255.0 * surface_albedo * peak, atten_[l], h, merge_texel, lobe);
  // Cut inside the quad unless its reach holds every corner (its tail is
  // summed over samples of the quad below).
  cand.cut = false;
  for (const glm::dvec3& corner : {quad.origin, quad.origin + quad.u, quad.origin + quad.v, quad.origin + quad.u + quad.v}) {
    const glm::dvec3 to = L - corner;
    cand.cut = cand.cut || glm::dot(to, to) > reach * reach;
  }
  // A spot is a map light times its cookie (two slots of a pass).
  bool pixel = !desc_.maps ||
               (is_spot_[l] && (!desc_.shapes || !projectable(scene_.lights[l]) || K < 2));
  if (desc_.l8_maps && !pixel) {
    const double brightness = c / std::max(k.x + (k.y + k.z * h) * h, 1e-12);
    pixel = tooBrightForL8Map(brightness, surface_albedo);
  }
  if (!pixel && !curved && is_spot_[l] && desc_.per_pixel_highp) {
    // So is a spot whose cookie misses its lobe past that: the estimate's
    // cookie term where its axis meets the quad (an exponent of 128 in a
    // 76-degree cone, seed 2000274, multi p99.9 162), else on its flank:
    // cos^n ~ exp(-n t^2 / 2) bends by n at the axis and by at most
    // 2 n exp(-3/2) = 0.45 n past it (seeds 1000477, 1000657, 1000674:
    // multi 16, 25, 20). Only where per pixel is highp: in mediump it
    // missed more (seed 1000717, Mali-400-class: max 1 from the cookie, 33).
    constexpr double kFlankBend = 0.45;
    const double levels = 255.0 * cookieLeftOver(int(l), surface_albedo * peak);
    pixel = (lobe > 0 ? 1.0 : kFlankBend) * levels > mapPixelLevels();
  }
  if (!pixel && !curved && desc_.maps) {
    // A light its maps cannot draw (its tail past the largest extent, or
    // too fine a peak for the map's texels) is lit per pixel.
    pixel = !mapCanDrawPair(s, int(l), base_color, cand.fit_error);
  }
  cand.pass = pixel ? PassKind::pixel : PassKind::map;
  cand.spot = is_spot_[l] && !pixel;
  if (curved) {
    // radial and volume on a planar surface: gathered and ranked as on any
    // plane (facing, reach, peak), drawn from light-relative coordinates.
    cand.curved = true;
    cand.pass = planePass(int(l), quad, d, surface_albedo, peak, cand.shape_error, cand.radial_error);
    cand.spot = is_spot_[l] && cand.pass != PassKind::pixel;
  }
}

void Planner::dropPastSaturation(SurfaceWork& w) {
  SurfacePlan& sp = plan_.surfaces[w.s];
  sp.saturated = 0;
  if (!scene_.surfaces[w.s].planar || !maySaturate(w.s)) return;
  // The quad, or the part of its plane that its window box sees.
  const Quad& q = scene_.surfaces[w.s].quad;
  glm::dvec3 corners[4] = {q.origin, q.origin + q.u, q.origin + q.v, q.origin + q.u + q.v};
  const bool white_ok = whiteAllowed();
  const bool whole = saturatingLights(w.s, corners, white_ok);
  const bool seen =
      !whole && w.in_front && seenCorners(w.window, w.s, corners) && saturatingLights(w.s, corners, white_ok);
  // (Every pixel drawn of the surface is inside its window box: white where
  // the part of the plane it sees is.)
  sp.white = (whole || seen) && saturation_white_;
  if (!whole && !seen && !saturatedInParts(w)) return;
  sp.saturated = dropUnkept(nullptr, nullptr);
  w.past_saturation = true;
  w.saturation_slack = saturation_slack_;
}

bool Planner::saturatedInParts(const SurfaceWork& w) {
  // The quad in quarters of (a, b), and those in quarters, while a part's
  // lights fall short of the margin over it: each part's own fewest lights
  // saturate it, so their union saturates every part (every light adds to
  // E). A part outside the view volume shows no pixel and needs none.
  // Where lights are far apart (a bright light over each half of a floor)
  // no few of them saturate the whole, and the surface drew every light.
  // The parts' tests cost kSaturationWork candidates' at most: 20 000
  // faint lights over a floor take none.
  const std::size_t n = candidates_.size();
  int depth = 0;
  while (depth < kSaturationDepth && (std::size_t(1) << (2 * (depth + 1))) * n <= kSaturationWork) ++depth;
  if (depth == 0) return false;
  const Quad& q = scene_.surfaces[w.s].quad;
  union_keep_.assign(n, 0);
  double slack = std::numeric_limits<double>::infinity();
  parts_.clear();
  parts_.push_back({glm::dvec2(0), glm::dvec2(1), 0});
  while (!parts_.empty()) {
    const Part part = parts_.back();
    parts_.pop_back();
    const Quad piece{q.origin + part.lo.x * q.u + part.lo.y * q.v, (part.hi.x - part.lo.x) * q.u,
                     (part.hi.y - part.lo.y) * q.v};
    if (part.depth > 0) {
      if (quadOutsideView(camera_, piece)) continue;
      const glm::dvec3 corners[4] = {piece.origin, piece.origin + piece.u, piece.origin + piece.v,
                                     piece.origin + piece.u + piece.v};
      // Not white: a part that keeps none needs every light the union drops.
      if (saturatingLights(w.s, corners, false)) {
        for (std::size_t i = 0; i < n; ++i) union_keep_[i] |= keep_[i];
        slack = std::min(slack, saturation_slack_);  // more lights there only add to it
        continue;
      }
    }
    if (part.depth >= depth) return false;
    const glm::dvec2 mid = 0.5 * (part.lo + part.hi);
    parts_.push_back({part.lo, mid, part.depth + 1});
    parts_.push_back({{mid.x, part.lo.y}, {part.hi.x, mid.y}, part.depth + 1});
    parts_.push_back({{part.lo.x, mid.y}, {mid.x, part.hi.y}, part.depth + 1});
    parts_.push_back({mid, part.hi, part.depth + 1});
  }
  // All of the union drawn: it fits the budget even with every one of them
  // per pixel, beside a merge, so none of them can fade.
  Counts kept;
  int count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (union_keep_[i]) kept.add(candidates_[i], 1), ++count;
  if (count == int(n) || std::max(passesFor(kept, false), passesFor(kept, true)) > desc_.budget - 1) return false;
  keep_.swap(union_keep_);
  saturation_slack_ = slack;
  return true;
}

int Planner::dropUnkept(std::vector<int>* alongside, std::vector<int>* dropped) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    if (!keep_[i]) {
      if (dropped) dropped->push_back(candidates_[i].light);
      continue;
    }
    if (alongside) (*alongside)[out] = (*alongside)[i];
    candidates_[out++] = candidates_[i];
  }
  const int gone = int(candidates_.size() - out);
  candidates_.resize(out);
  if (alongside) alongside->resize(out);
  return gone;
}

namespace {

// Whether every channel the surface has (a base colour above 0: a channel
// of 0 stays 0) is at `margin` or past it.
bool pastMargin(const glm::dvec3& albedo_e, const glm::dvec3& base, double margin) {
  for (int ch = 0; ch < 3; ++ch)
    if (base[ch] > 0 && !(albedo_e[ch] >= margin)) return false;
  return true;
}

}  // namespace

bool Planner::maySaturate(int s) const {
  double peaks = 0;
  for (const Candidate& c : candidates_) peaks += c.peak;
  return maySaturate(s, candidates_.size(), peaks);
}

bool Planner::maySaturate(int s, std::size_t count, double peaks) const {
  // The cheap test that most surfaces fail, before any region is found: no
  // channel can pass the margin with every light at its peak (its largest
  // channel's most on the surface). Keeping one light of one gains nothing;
  // one light may take it white.
  if (count < (whiteAllowed() ? 1u : 2u)) return false;
  const Surface& surface = scene_.surfaces[s];
  return pastMargin(least_albedo_[size_t(surface.material)] * (scene_.ambient + peaks),
                    scene_.materials[surface.material].base_color, 1.0);
}

bool Planner::saturatingLights(int s, const glm::dvec3* corners, bool white_ok) {
  // The output is clamp(albedo x E) per channel, and every light adds to E:
  // where the ambient and some lights take albedo x E to 1 or more at every
  // point of a region of the plane, the other lights change no pixel there.
  // A point light's least E on a convex region is at its farthest corner
  // (c (h / d) / att(d) falls with d). A spot's cos to its axis is at least
  // its least at the corners where those are all inside its cone: {cos >=
  // t > 0} is convex. Its corners must be inside 0.9 of the cone, off the
  // cookie's filtered edge; else it counts 0.
  // Those kept must reach kSaturationMargin, so that what draws them (maps,
  // merges, tables) would have to fall short of the contract by a third
  // before a dropped light could show. The fewest are kept, largest first,
  // and only where they fit the budget in one pass of each kind, so that
  // none of them can fade.
  // (maySaturate first.) A channel whose base colour is 0 stays 0; the
  // others need their least albedo (a texture's darkest texel) x E past
  // the margin.
  const Surface& surface = scene_.surfaces[s];
  const glm::dvec3& albedo = least_albedo_[size_t(surface.material)];
  const glm::dvec3& base = scene_.materials[surface.material].base_color;
  glm::dvec3 sum = albedo * scene_.ambient;
  saturating_.clear();
  saturation_white_ = false;
  // The kept lights' sum, as counted, must reach 1 plus half a level for
  // each pass the surface may draw (8-bit blending rounds each).
  const double level = 1 + 0.5 * (desc_.budget + 1) / 255.0;
  // White: nothing drawn but the base pass, at kWhiteAmbient. Each channel
  // the surface has needs its least albedo to clamp there.
  if (white_ok)
    for (int ch = 0; ch < 3; ++ch)
      if (base[ch] > 0 && !(albedo[ch] * kWhiteAmbient >= 2)) white_ok = false;
  const double white_level = desc_.per_pixel_highp ? kWhiteLevelHighp : kWhiteLevelMediump;
  const double least_level = white_ok ? std::min(level, white_level) : level;
  const bool merges = merge_ok_[size_t(s)] && desc_.method != Method::multi;
  // A bound first, with no corner's distance: every light's farthest corner
  // is at least half the corners' widest span away, and its g falls with
  // distance (attenuation terms >= 0; a spot's lobe <= 1). Where all of
  // them at that bound fall short of the margin, so do the exact ones
  // (most of a surface's many faint lights: 20 000 over a floor).
  {
    double span2 = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) span2 = std::max(span2, glm::dot(corners[a] - corners[b], corners[a] - corners[b]));
    const double near = 0.5 * std::sqrt(span2);
    glm::dvec3 bound = sum;
    for (const Candidate& c : candidates_) {
      if (!(c.h > 0)) continue;
      const glm::dvec3& k = atten_[c.light];
      const double g = k.x >= 0 && k.y >= 0 && k.z >= 0
                           ? (c.h / std::max(near, c.h)) / std::max(attenuationAt(k, near), 1e-300)
                           : std::numeric_limits<double>::infinity();
      bound += albedo * scene_.lights[size_t(c.light)].color * g;
    }
    if (!pastMargin(bound * (1 + 1e-9), base, least_level)) return false;
  }
  // Every light at its exact least: the contract's least E over the region
  // (the reference sums every light whole, past its reach too; those past
  // it, not candidates, only add).
  glm::dvec3 white = sum;
  for (size_t i = 0; i < candidates_.size(); ++i) {
    const Candidate& c = candidates_[i];
    if (!(c.h > 0)) continue;
    const Light& light = scene_.lights[size_t(c.light)];
    const glm::dvec3& L = now_->position(size_t(c.light));
    // One square root for a point light: the largest of the corners'
    // lengths bit for bit (sqrt is monotone and correctly rounded).
    double far2 = 0, lobe = 1;
    const bool spot = is_spot_[c.light];
    for (int k = 0; k < 4; ++k) {
      const glm::dvec3 to = L - corners[k];
      const double d2 = glm::dot(to, to);
      far2 = std::max(far2, d2);
      if (spot) {
        const double d = std::sqrt(d2);
        lobe = std::min(lobe, d > 0 ? glm::dot(corners[k] - L, light.direction) / d : 0.0);
      }
    }
    const double far = std::sqrt(far2);
    if (spot) {
      if (!(lobe >= std::cos(glm::radians(0.9 * light.cutoff_deg)) && lobe > 0)) continue;
      lobe = light.exponent == 0 ? 1.0 : std::pow(lobe, light.exponent);
    }
    const double g = lobe * (c.h / std::max(far, c.h)) / std::max(attenuationAt(atten_[c.light], far), 1e-300);
    // What it counts for: its least albedo x E, less what drawing it may
    // miss. From a map, table or merge a third of it is counted off (so
    // those would have to fall short of the contract by a third before a
    // dropped light could show). A point light drawn per pixel in highp is
    // the contract as the reference draws it: less its cut-off (its pass
    // is clipped to its reach) and, where the surface may merge it, the
    // merge's misses (kMergedTexelLevels, or a split's far field, and a
    // level of the merge's rounding). Counted a third off, a floor whose
    // one light, per pixel with 8-bit maps, took its far corners to 1.25
    // drew 20 more lights that could not show.
    const glm::dvec3 exact = albedo * light.color * g;
    white += exact * (1 - 1e-6);
    glm::dvec3 least = exact * (level / kSaturationMargin);
    const bool pixel_drawn = c.pass == PassKind::pixel && !spot && desc_.per_pixel_highp;
    if (pixel_drawn) {
      const double off = cutoff() * maxChannel(albedo) + (merges ? (1 + kMergedTexelLevels) / 255.0 : 0.0);
      least = glm::max(glm::max(exact * (1 - 1e-6) - off, 0.0), least);
    }
    // Ranked by its least channel of those the surface has.
    double share = std::numeric_limits<double>::infinity();
    for (int ch = 0; ch < 3; ++ch)
      if (base[ch] > 0) share = std::min(share, least[ch]);
    if (share > 0 && std::isfinite(share)) saturating_.push_back({share, int(i), least, pixel_drawn ? glm::dvec3(0) : exact - least});
  }
  // White: no light need be drawn, and none is kept (auto: a white floor
  // lit by 19 lights drew 13 passes where `vertex`, clamping at its
  // vertices, drew it white in one; corpus seed 6003).
  if (white_ok && pastMargin(white, base, white_level)) {
    keep_.assign(candidates_.size(), 0);
    saturation_slack_ = std::numeric_limits<double>::infinity();
    saturation_white_ = true;
    return true;
  }
  // All of them together short of the margin: no few of them pass it (and
  // no sort). Tiles of many faint lights end here.
  glm::dvec3 all = sum;
  for (const Saturating& x : saturating_) all += x.least;
  if (!pastMargin(all, base, level)) return false;
  std::sort(saturating_.begin(), saturating_.end(),
            [](const Saturating& a, const Saturating& b) { return a.share > b.share || (a.share == b.share && a.index < b.index); });
  std::size_t kept = 0;
  int map_slots = 0, pixel = 0;
  while (!pastMargin(sum, base, level) && kept < saturating_.size()) {
    const Candidate& c = candidates_[size_t(saturating_[kept].index)];
    (c.pass == PassKind::pixel ? pixel : map_slots) += c.pass == PassKind::pixel ? 1 : c.slots();
    sum += saturating_[kept++].least;
  }
  if (!pastMargin(sum, base, level) || kept == candidates_.size()) return false;
  const int passes = (map_slots > 0 ? 1 : 0) + (pixel > 0 ? 1 : 0);
  if (map_slots > desc_.lights_per_pass || pixel > desc_.reference_lights_per_pass || passes > desc_.budget) return false;
  keep_.assign(candidates_.size(), 0);
  // How far what draws the kept lights may fall short (the estimate's
  // misses, in levels): their sum past `level` as counted, and what was
  // counted off their maps', tables' and merges' share (not off per-pixel
  // ones': theirs was the merge's, which the estimate counts apart).
  glm::dvec3 spare = sum - level;
  for (std::size_t k = 0; k < kept; ++k) {
    keep_[size_t(saturating_[k].index)] = 1;
    spare += saturating_[k].spare;
  }
  double slack = std::numeric_limits<double>::infinity();
  for (int ch = 0; ch < 3; ++ch)
    if (base[ch] > 0) slack = std::min(slack, 255.0 * spare[ch]);
  saturation_slack_ = slack;
  return true;
}

// The tails the candidates leave past their reach, where they add most.
void Planner::cutTails(SurfaceWork& w) {
  if (w.curved) return;
  const Quad& quad = scene_.surfaces[w.s].quad;
  const double eps = cutoff();
  // The tails the candidates leave past their reach, where they add most:
  // their sum at a 7 x 7 grid of the quad (each at most eps, and far less
  // away from its cut, so n eps would send a floor of 32 lights per pixel).
  cut_tails_.clear();
  for (const Candidate& c : candidates_)
    if (c.cut) cut_tails_.push_back({now_->position(size_t(c.light)), atten_[c.light], c.reach * c.reach,
                                     now_->brightest(size_t(c.light)), c.h});
  const std::size_t cut = cut_tails_.size();
  // One cut light: eps, its tail where its cut crosses the quad (exactly
  // at a plane reach, c (h / d) / att(d) = eps; below it at a sphere's).
  if (cut > kMaxTailLights || cut == 1) {
    w.tails += eps * double(cut);
    return;
  }
  if (cut == 0) return;
  // Lights outer, the grid's points inner (each point's sum in the lights'
  // order, as before): the inner loop has no dependence from one point to
  // the next, so it runs in vector lanes (sqrt without errno: CMakeLists).
  constexpr int kGrid = 7, kPoints = kGrid * kGrid, kPadded = 52;  // a multiple of 4 lanes
  alignas(32) double px[kPadded], py[kPadded], pz[kPadded], sum[kPadded] = {};
  for (int n = 0; n < kPadded; ++n) {
    const int i = std::min(n, kPoints - 1) / kGrid, j = std::min(n, kPoints - 1) % kGrid;
    const glm::dvec3 p = quad.origin + (double(i) / (kGrid - 1)) * quad.u + (double(j) / (kGrid - 1)) * quad.v;
    px[n] = p.x, py[n] = p.y, pz[n] = p.z;
  }
  for (const CutTail& t : cut_tails_) {
    const double tx = t.position.x, ty = t.position.y, tz = t.position.z;
    const double kc = t.k.x, kl = t.k.y, kq = t.k.z, reach2 = t.reach2, brightest = t.brightest, h = t.h;
    for (int n = 0; n < kPadded; ++n) {
      const double dx = tx - px[n], dy = ty - py[n], dz = tz - pz[n];
      const double d2 = dx * dx + dy * dy + dz * dz;
      const double d = std::sqrt(d2);
      // tailPast(l, d) h / d (h / d <= 1: within eps); 0 inside its reach.
      // (std::min and std::max as selects, which vectorise.)
      const double att = kc + kl * d + kq * d * d;
      const double lit = brightest / (att < 1e-12 ? 1e-12 : att);
      const double tail = (lit < eps ? lit : eps) * h / d;
      sum[n] += d2 > reach2 ? tail : 0.0;
    }
  }
  double worst = 0;
  for (int n = 0; n < kPoints; ++n) worst = std::max(worst, sum[n]);
  w.tails += worst;
}

// Footprints: each candidate's rectangle of (a, b), its Morton key, and
// what auto's costs need (the footprints' shares, the lights a merge takes).
void Planner::footprints(SurfaceWork& w) {
  const double surface_albedo = w.albedo;
  const glm::dvec2 radius_scale = w.radius_scale;
  double& area_sum = w.area_sum;  // footprints' shares of the surface
  int& still_count = w.still_count;  // lights a merge may take
  // Footprints (only now, for the lights that reach): the disc where the
  // light falls below the cut-off on the plane (planeReach), as a
  // rectangle of (a, b).
  for (Candidate& cand : candidates_) {
    if (cand.curved) {
      cand.lo = glm::dvec2(0), cand.hi = glm::dvec2(1);
      area_sum += 1;
      continue;
    }
    placeFootprint(cand, radius_scale);
    // For auto's costs (below), while the candidate is at hand.
    area_sum += cand.footprintShare();
    still_count += mergeable(cand, surface_albedo);
  }
  plan_.surfaces[w.s].reaching = int(candidates_.size()) + plan_.surfaces[w.s].saturated;
}

void Planner::placeFootprint(Candidate& c, glm::dvec2 radius_scale) {
  const double r = c.discRadius();
  c.lo = glm::clamp(c.ab - r * radius_scale, 0.0, 1.0);
  c.hi = glm::clamp(c.ab + r * radius_scale, 0.0, 1.0);
  c.key = mortonKey(0.5 * (c.lo + c.hi));
}

bool Planner::mergeable(const Candidate& c, double surface_albedo, bool moving) const {
  // A merge's texels would blur a spot's step at its cone's edge: spots
  // merge only where that step is small (a hard-edged spot took the
  // corpus' seed 5001 to p99.9 211 under merged), else they get passes.
  const bool soft = (!is_spot_[c.light] ||
                     c.peak * spot_edge_[c.light] * surface_albedo * 255.0 <= kMergedSpotEdgeLevels) &&
                    (c.merge_error <= kMergedTexelLevels ||
                     // or no worse than its cookie would draw it, where a
                     // cookie would (not where it would go per pixel: a
                     // spot of c / D0 110 merged at 1242 levels' miss
                     // drew 10 / 22 where per pixel drew 0, seed 1000474).
                     // Under merged; under auto only where per pixel is
                     // mediump, else auto draws such a spot per pixel (seed
                     // 2000084: merged at up to 122 levels' miss, p99.9 8;
                     // seed 1000717, Mali-400-class: max 1 merged, 33 per
                     // pixel in mediump).
                     ((desc_.method == Method::merged || !desc_.per_pixel_highp) && is_spot_[c.light] &&
                      c.pass != PassKind::pixel &&
                      c.merge_error <= 255.0 * surface_albedo * c.peak * cookie_error_[c.light]));
  // merged: every such light; auto: the static ones (and where a merge is
  // redone each frame, the moving ones).
  return soft && (desc_.method == Method::merged || moving || is_still_[c.light]);
}

double Planner::splitWindow(const Candidate& c, double surface_albedo, double texel, double& far_peak,
                            double& far_levels) const {
  // Still point lights on a plane, which the merge would take but for its
  // texels (too near the plane: mergedTexelLevels past kMergedTexelLevels).
  far_peak = far_levels = 0;
  if (c.curved || is_spot_[c.light] || !(c.h > kMinHeight) || !std::isfinite(c.reach) ||
      (c.pass != PassKind::map && c.pass != PassKind::pixel) ||
      !(desc_.method == Method::merged || is_still_[c.light]))
    return 0;
  // Past W / 2 the far field F = E smoothstep(W / 2, W, d) bends on the
  // scale of W, not of h: |laplacian F| <= kFarFieldLaplacian E(W / 2) / W^2
  // (E's own h / d^3-like bend, the step's 24 / W^2 and their cross term,
  // with a margin), and a texel t apart misses |laplacian F| t^2 / 8 of it.
  constexpr double kFarFieldLaplacian = 128;
  const double c_max = now_->brightest(size_t(c.light));
  const glm::dvec3& k = atten_[c.light];
  // The smallest window (doubling from 4 h) whose far field the texels hold;
  // its near field must stay well inside the light's footprint, or the
  // split saves nothing over one pass of the whole light.
  for (double W = 4 * c.h; W <= 0.5 * c.reach; W *= 2) {
    const double d = 0.5 * W;
    const double peak = c_max * (c.h / d) / std::max(attenuationAt(k, d), 1e-12);
    const double levels = 255.0 * surface_albedo * peak * std::min(1.0, kFarFieldLaplacian * texel * texel / (8 * W * W));
    if (levels <= kSplitFarLevels) {
      far_peak = peak, far_levels = levels;
      return W;
    }
  }
  return 0;
}

void Planner::Counts::add(const Candidate& c, int sign) {
  if (c.pass == PassKind::pixel) {
    pixel += sign;
    return;
  }
  const int m = c.pass == PassKind::map ? 0 : c.pass == PassKind::radial ? 1 : 2;
  (c.spot ? spots : points)[m] += sign;
}

int Planner::passesFor(const Counts& n, bool per_pixel) const {
  const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
  if (per_pixel) {
    const int all = n.pixel + n.spots[0] + n.points[0] + n.spots[1] + n.points[1] + n.spots[2] + n.points[2];
    return (all + R - 1) / R;
  }
  const int radial_slots = std::min(K, kMaxRadialSlots);
  return packedPasses(n.spots[0], n.points[0], K) + packedPasses(n.spots[1], n.points[1], radial_slots) +
         packedPasses(n.spots[2], n.points[2], radial_slots) + (n.pixel + R - 1) / R;
}

void Planner::rank(SurfaceWork& w) {
  const int s = w.s;
  Counts& total = w.total;
  for (const Candidate& c : candidates_) total.add(c, 1);
  // Rank: brightest first; ties by index, so the order is stable. When all
  // of them fit the budget the rank changes nothing, so it is skipped.
  {
    const bool all_fit = passesFor(total, false) <= desc_.budget - 1;
    if (!all_fit || merge_ok_[s]) {
      // Keys sorted, then the candidates moved once: a sort of 20 000
      // candidates themselves was a twelfth of the tile planning.
      rank_keys_.clear();
      bool light_order = true;  // as gather leaves them
      for (std::size_t i = 0; i < candidates_.size(); ++i) {
        rank_keys_.push_back({candidates_[i].peak, candidates_[i].light, int(i)});
        light_order = light_order && (i == 0 || candidates_[i - 1].light < candidates_[i].light);
      }
      // Many, in light order: a stable radix sort of the peaks gives the
      // same order, in linear time (a comparison sort of 20 000 was a
      // sixteenth of the tile planning).
      if (light_order && rank_keys_.size() >= 256)
        sortByPeakDescending(rank_keys_, rank_scratch_);
      else
        std::sort(rank_keys_.begin(), rank_keys_.end(), [](const RankKey& a, const RankKey& b) {
          return a.peak != b.peak ? a.peak > b.peak : a.light < b.light;
        });
      ranked_.clear();
      for (const RankKey& k : rank_keys_) ranked_.push_back(candidates_[size_t(k.index)]);
      std::swap(candidates_, ranked_);
    }
  }
}

// Choose: auto's policy (whether the surface's lights all go per pixel) and
// the merge (which lights its merged texture takes).
void Planner::choose(SurfaceWork& w) {
  const int s = w.s;
  const Surface& surface = scene_.surfaces[s];
  SurfacePlan& sp = plan_.surfaces[s];
  const bool curved = w.curved;
  const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
  const int still_count = w.still_count;
  const double area_sum = w.area_sum;
  const auto mergeable = [&](const Candidate& c) { return this->mergeable(c, w.albedo, w.merge_moving); };
  bool& all_per_pixel = w.all_per_pixel;
  int& merged = w.merged;
  double& merge_texels = w.merge_texels;  // levels the merge's texels miss, summed over its lights
  // auto: the surface's lights all per pixel, when that is cheaper than
  // merging the static ones and packing the rest (passesCost, by the cost profile).
  // (A surface cut into tiles decides it per tile: tilePolicy.)
  if (desc_.method == Method::automatic && !candidates_.empty() && !curved && !w.tiling) {
    const int n = int(candidates_.size()), still = still_count;
    const double area = area_sum / n;  // mean footprint share: passes are clipped to them
    const bool merges = merge_ok_[s] && still > 0;
    const CostProfile& cost = desc_.costs;
    const double F = w.fragments;
    // Lights drawn in passes, per kind: map slots and per-pixel lights, and
    // their footprints' shares summed per slot. Each kind's passes are priced
    // over its own lights' mean share: one small spot per pixel beside two
    // lights that cover the wall was priced over the mean of all three, 0.69
    // of it for its 0.08 (seed 6022, sent all per pixel at 1.3 times multi's
    // time).
    struct Load {
      int map_slots = 0, pixel = 0;
      double map_area = 0, pixel_area = 0;
      void add(const Candidate& c) {
        if (c.pass == PassKind::pixel)
          ++pixel, pixel_area += c.footprintShare();
        else
          map_slots += c.slots(), map_area += c.slots() * c.footprintShare();
      }
    };
    const auto priced = [&](const Load& l, bool first) {
      const auto mean = [](double sum, int count) { return count > 0 ? sum / count : 0.0; };
      return passesCost(l.map_slots, K, false, F, mean(l.map_area, l.map_slots), first) +
             passesCost(l.pixel, R, true, F, mean(l.pixel_area, l.pixel), first && l.map_slots == 0);
    };
    const auto passes = [&](const Load& l) { return (l.map_slots + K - 1) / K + (l.pixel + R - 1) / R; };
    // What is left to draw after the merge, and what there is to draw without it.
    Load left, all;
    for (const Candidate& c : candidates_) {
      all.add(c);
      if (!(merges && mergeable(c))) left.add(c);
    }
    // The merge's draw: a base pass of two fetches (albedo, merge).
    const double merged_draw = cost.draw_us * 1e3 + F * (cost.fragment_ns + cost.fetch_ns);
    double planned = (merges ? merged_draw : 0.0) + priced(left, !merges);
    if (merges) {
      // Or no merge: every light in passes, the first folded into the base.
      // A merge's draw is a pass of its own; where the lights left beside it
      // need passes anyway and all of them fit the budget without it, it may
      // cost more than it saves (the demo: one static light beside an
      // orbiting one and a spot, one pass a surface unmerged).
      const double unmerged = priced(all, true);
      w.skip_merge = passes(all) <= desc_.budget && unmerged < planned;
      if (w.skip_merge) planned = unmerged;
    }
    if (merge_ok_[s] && !merges) {
      // Or the moving lights merged too, the merge redone each frame: each
      // of its texels evaluates each of its lights (merge_texel_ns), in
      // passes of K lights, then the merge's draw. One light whose map
      // cannot hold its long tail costs a per-pixel pass over the surface
      // otherwise (tests/scenes/lm_long_tail.json).
      int moving = 0;
      Load rest;
      for (const Candidate& c : candidates_) {
        if (this->mergeable(c, w.albedo, true))
          ++moving;
        else
          rest.add(c);
      }
      const double texels = double(sp.merged_width) * sp.merged_height;
      const double redo = cost.merge_texel_ns * texels * std::min(moving, kMaxMergedLights) +
                          (cost.pass_us + cost.draw_us) * 1e3 * double((moving + K - 1) / K);
      const double remerged = merged_draw + redo + priced(rest, false);
      w.merge_moving = moving > 0 && 1 + passes(rest) <= desc_.budget && remerged < planned;
      if (w.merge_moving) planned = remerged;
    }
    const double per_pixel = passesCost(n, R, true, F, area, true);
    all_per_pixel = (n + R - 1) / R <= desc_.budget && per_pixel < planned;
    if (all_per_pixel) w.merge_moving = false;
    // Or every light from radial tables, as the radial method draws a plane
    // (docs/planner.md, "Tables on a plane"): planSurface gathers it again.
    if (tablesCostLess(w, all_per_pixel ? per_pixel : planned)) {
      w.as_radial = true;
      all_per_pixel = w.merge_moving = w.skip_merge = false;
      return;
    }
  }
  // A curved piece: its tables' (and volumes', priced as tables) passes, or
  // all of its lights per pixel where that costs less (on llvmpipe the
  // contract per pixel beats a table's fetch: duck_points). Its passes are
  // not clipped, so each covers the piece (docs/planner.md, "Curved pieces").
  if (desc_.method == Method::automatic && !candidates_.empty() && curved) {
    const int n = int(candidates_.size());
    int shape_slots = 0, spots = 0, pixel = 0;
    for (const Candidate& c : candidates_) {
      if (c.pass == PassKind::pixel) {
        ++pixel;
        continue;
      }
      shape_slots += c.slots(), spots += c.spot;
    }
    const double F = w.fragments;
    const double planned = tablesCost(shape_slots, n - pixel, spots, F) + passesCost(pixel, R, true, F, 1.0, shape_slots == 0);
    const double per_pixel = passesCost(n, R, true, F, 1.0, true);
    all_per_pixel = pixel < n && (n + R - 1) / R <= desc_.budget && per_pixel < planned;
  }

  // Merge: static lights in auto, every point light in merged, within the budgets.
  // auto merges only where some light merges whole: a merge that would hold
  // only near lights' far fields costs its draw and their near fields'
  // pass, where each light's own pass does (seed 5010's saturating light,
  // merged and per pixel on three surfaces).
  const bool merges_whole = desc_.method != Method::automatic || w.still_count > 0 || w.merge_moving;
  const bool can_merge =
      merge_ok_[s] && desc_.method != Method::multi && !all_per_pixel && !curved && !w.skip_merge && merges_whole;
  if (can_merge) {
    PlannedPass pass;
    pass.kind = PassKind::merged;
    pass.first = int(plan_.lights.size());
    double peak = maxChannel(scene_.ambient);
    // An 8-bit merge of E clamps it at the headroom, where albedo x E may
    // still be under 1: a light that would take the merge's summed peaks
    // past it stays in passes (seed 1000102 on a GLES2-minimum device: E of
    // 133 merged over 2 drew a textured wall 149 levels dark). The sum bounds
    // E loosely, and costs goal_room_static's floor a pass there; a light's
    // own peak alone left another corpus scene at p99.9 75.
    const bool clamps = desc_.merged_texel_bytes == 4 && !plan_.surfaces[s].merged_albedo;
    const auto fits = [&](double more) { return !clamps || peak + more <= kMergedHeadroom8; };
    for (Candidate& c : candidates_) {
      if (merged == kMaxMergedLights) break;
      const bool whole = mergeable(c);
      if (whole && !fits(c.peak)) continue;  // drawn in passes
      if (whole) {
        plan_.lights.push_back({c.light, 1.f});
        merge_texels += c.merge_error;
        peak += c.peak;
        c.light = -1 - c.light;  // taken
        ++merged;
        continue;
      }
      // A still light too near the plane for the merge's texels: its far
      // field merged, its near field a per-pixel candidate clipped to the
      // window's disc (docs/planner.md, "Near lights").
      double far_peak = 0, far_levels = 0;
      const double W = splitWindow(c, w.albedo, w.merge_texel, far_peak, far_levels);
      if (W <= 0 || !fits(far_peak)) continue;
      plan_.lights.push_back({c.light, 1.f, float(W)});
      merge_texels += far_levels;
      peak += far_peak;
      ++merged;
      c.window = W;
      c.reach = W;
      c.pass = PassKind::pixel;
      c.cut = false;  // the merge holds all past the window
      placeFootprint(c, w.radius_scale);
    }
    pass.count = merged;
    if (merged > 0) plan_.passes.push_back(pass);
    const glm::dvec3 base = scene_.materials[surface.material].base_color;
    sp.merged_peak = peak * (sp.merged_albedo ? maxChannel(base) : 1.0);
  }
  sp.kind = merged > 0 ? PassKind::merged : PassKind::map;
  w.budget = desc_.budget - (merged > 0 ? 1 : 0);
}

// Fade: the lights left after the merge, in rank order, while the passes
// they need fit the budget; those past it fade out.
void Planner::fade(SurfaceWork& w) {
  SurfacePlan& sp = plan_.surfaces[w.s];
  Counts& taken = w.taken;
  double& threshold = w.threshold;  // peak of the first light left out
  double& left_out = w.left_out;
  // The rest in rank order while the passes they need fit the budget.
  group_.clear();
  for (Candidate& c : candidates_) {
    if (c.light < 0) continue;
    if (!fitsBudget(taken, c, w)) {
      threshold = c.peak;
      break;
    }
    group_.push_back(int(&c - candidates_.data()));
    c.in = true;
  }
  // Fade: weight 0 at the threshold, 1 from (1 + band) x threshold; it is a
  // continuous function of continuously moving peaks, so nothing pops.
  for (const Candidate& c : candidates_) {
    if (c.light < 0) continue;
    const double weight = c.in ? w.weightOf(c.peak) : 0.0;
    if (weight < 1) {
      plan_.faded.push_back(c.light);
      left_out += (1 - weight) * c.peak;
    }
  }
  sp.faded_count = int(plan_.faded.size()) - sp.first_faded;
}

double Planner::mapPixelLevels() const {
  return desc_.method == Method::automatic ? std::max(kMapPixelLevels, desc_.error_target - 1) : kMapPixelLevels;
}

double Planner::cookieLeftOver(int l, double a) const {
  // Largest where the spot is unsaturated: at its peak, or past a saturated
  // one where the lobe still bends (1 + ln of its excess).
  return (a <= 1 ? a : 1 + std::log(a)) * cookie_error_[size_t(l)];
}

double Planner::mergeMisses(const SurfaceWork& w) const {
  // An 8-bit merge holds E over a headroom of 2 (a level of quantization);
  // and its texels (merge_texels).
  return (w.merged > 0 && mergedInScratch(plan_.surfaces[w.s]) ? 1.0 : 0.0) + w.merge_texels;
}

double Planner::mapLeftOver(const Candidate& c) const {
  // An 8-bit map rounds g to 1/255: half a step of its peak.
  return c.peak * c.fit_error + (desc_.l8_maps ? c.peak * (0.5 / 255.0) : 0.0);
}

bool Planner::fitsBudget(Counts& taken, const Candidate& c, const SurfaceWork& w) const {
  Counts next = taken;
  next.add(c, 1);
  if (passesFor(next, w.all_per_pixel) > w.budget) return false;
  taken = next;
  return true;
}

// Estimate: the levels the plan's passes miss (docs/accuracy.md, "The
// estimate"); auto sends lights per pixel where that meets its target.
void Planner::estimate(SurfaceWork& w) {
  SurfacePlan& sp = plan_.surfaces[w.s];
  const double albedo = w.albedo;
  const double tails = w.tails;
  const bool all_per_pixel = w.all_per_pixel;
  const Counts& taken = w.taken;
  const int merged = w.merged, budget = w.budget;
  // What the passes miss besides (docs/accuracy.md, "The estimate"): each
  // light map's fit left-over times the light's peak (a table's or volume's
  // filtering error for radial and volume); half a level of 8-bit rounding
  // per additive pass, growing like the root of the passes (lm_room_32
  // measured p99.9 6, 3, 2 for 32, 11, 5 passes a surface); the merge's
  // texels and 8-bit quantization; the tails cut past the lights' reach;
  // and, as whole levels, the one level any difference may flip. auto draws
  // the map lights per pixel (reference passes) when that estimate passes
  // the target and they fit the budget so; that costs more, so only then.
  const double tail_levels = 255.0 * albedo * tails;
  bool& maps_per_pixel = w.maps_per_pixel;
  bool& curved_per_pixel = w.curved_per_pixel;
  maps_per_pixel = all_per_pixel;
  // Past saturation (dropPastSaturation) every pixel is clamp(albedo x E)
  // = 1 in each channel it has, drawn or exact, while what the passes miss
  // of the kept lights stays within their slack (saturation_slack): nothing
  // to see but the one level any difference may flip.
  // What the merge misses stays where a tile's lights all go per pixel
  // beside the surface's merge (counted for nothing there, seed 2000084's
  // floor estimated 1, measured p99.9 8).
  const double merge = mergeMisses(w);
  w.levels_but_rounding = std::numeric_limits<double>::infinity();
  if (all_per_pixel) {
    const int passes = passesFor(taken, true) + (merged > 0 ? 1 : 0);
    sp.estimated_error = wholeLevels(w.past_saturation ? 0.0 : roundingLevels(passes) + merge + tail_levels);
  } else {
    // Cookies' left-overs sit at their lobes' peaks, which seldom meet:
    // the largest of them, not their sum.
    double lattice = 0, largest_lattice = 0, shapes = 0, cookies = 0;
    for (int i : group_) {
      const Candidate& c = candidates_[i];
      if (c.pass == PassKind::radial || c.pass == PassKind::volume) shapes += c.shape_error;
      if (c.pass != PassKind::map) continue;
      if (c.spot) cookies = std::max(cookies, cookieLeftOver(c.light, albedo * c.peak));
      // Its own left-over, over the extent it lights on this surface
      // (mapCanDrawPair). It was the larger of that and a table's, taken
      // over u to 10 at the mix's nearest cell of a 64 x 64 grid: a dim
      // light 7.6 from a wall (mix 98% constant, its extent u < 0.6) was
      // counted at 11 levels for its 0.3, and sent the wall per pixel (seed
      // 6022, measured 0 with maps). The renderer may draw a dim light from
      // a coarser lattice's map, within half a level of this (LightMapCache
      // kShareLevels): over 1000 corpus scenes the estimates hold the
      // measured p99.9 as often either way (docs/accuracy.md).
      lattice += mapLeftOver(c);
      largest_lattice = std::max(largest_lattice, mapLeftOver(c));
    }
    const int passes = passesFor(taken, false) + (merged > 0 ? 1 : 0);
    double lattice_levels = 255.0 * albedo * lattice;
    // The sum takes every light's largest left-over at one pixel; where
    // that sends auto per pixel, where they fall (seed 5006's floor: two
    // lights past white 3.5 apart summed 3.0 levels, estimate 4, measured
    // p99.9 2 with maps, and auto drew it per pixel). Not where the
    // largest alone, which they meet at least, keeps it past.
    const double besides = 255.0 * (albedo * shapes + cookies) + merge + roundingLevels(passes) + tail_levels;
    if (desc_.method == Method::automatic && wholeLevels(lattice_levels + besides) > desc_.error_target &&
        !(wholeLevels(255.0 * albedo * largest_lattice + besides) > desc_.error_target))
      lattice_levels = std::min(lattice_levels, latticeWhereTheyMeet(w));
    // Not the maps' filtering model (mapFilterLevels): it bounds the worst
    // texel cell of a peak, and added here it sent the demo's floor per
    // pixel (2 levels predicted, p99.9 2 measured with maps).
    const double short_levels = lattice_levels + 255.0 * (albedo * shapes + cookies) + merge;
    const bool saturated = w.past_saturation && short_levels <= w.saturation_slack;
    sp.estimated_error = wholeLevels(saturated ? 0.0 : short_levels + roundingLevels(passes) + tail_levels);
    w.levels_but_rounding = saturated ? -1.0 : short_levels + tail_levels;
    // Per pixel: the map lights first; then the tables' and volumes' too,
    // where the maps' alone leave the surface past the target (the tables
    // of 43 lights over a curved piece summed 9 levels, seed 1000902).
    // Only where that meets the target, or gains more than the target:
    // per pixel does not bring back cut tails or merges' texels (3000
    // lights over a floor sent their 8 multi passes to 2 per-pixel ones).
    const auto tryPerPixel = [&](bool curved_too) {
      Counts pixel = taken;
      for (int m = 0; m < (curved_too ? 3 : 1); ++m)
        pixel.pixel += pixel.spots[m] + pixel.points[m], pixel.spots[m] = pixel.points[m] = 0;
      if (pixel.pixel == taken.pixel) return false;
      const double pixel_error = wholeLevels(255.0 * albedo * (curved_too ? 0.0 : shapes) +
                                             roundingLevels(passesFor(pixel, false) + (merged > 0 ? 1 : 0)) + merge +
                                             tail_levels);
      if (passesFor(pixel, false) > budget ||
          !(pixel_error <= desc_.error_target || sp.estimated_error - pixel_error > desc_.error_target))
        return false;
      sp.estimated_error = pixel_error;
      return true;
    };
    if (desc_.method == Method::automatic && sp.estimated_error > desc_.error_target) {
      maps_per_pixel = tryPerPixel(false);
      if (maps_per_pixel) w.levels_but_rounding = std::numeric_limits<double>::infinity();
      if (sp.estimated_error > desc_.error_target && shapes > 0 && tryPerPixel(true))
        curved_per_pixel = maps_per_pixel = true;
    }
  }
}

double Planner::latticeWhereTheyMeet(const SurfaceWork& w) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  // Not in tiles: each would grid the whole quad, a few hundred a frame.
  if (w.curved || w.tiling || desc_.l8_maps) return kNone;
  const int steps = latticeSteps();
  struct Met {
    SeenFitProfile profile;
    glm::dvec3 foot;
    double h;
  };
  // The lights whose left-overs may meet, and the key of last time's
  // answer on this surface (static lights ask the same every frame).
  MeetMemo& memo = meet_memo_[size_t(w.s)];
  meet_key_.clear();
  for (int i : group_) {
    const Candidate& c = candidates_[i];
    if (c.pass != PassKind::map || c.fit_error == 0) continue;
    if (meet_key_.size() == kMaxMeetingLights) return kNone;
    meet_key_.push_back({c.light, now_->position(size_t(c.light))});
  }
  if (memo.epoch == lights_epoch_ && memo.albedo == w.base_color && memo.key == meet_key_) return memo.levels;
  std::array<Met, kMaxMeetingLights> met;
  int count = 0;
  for (const auto& [l, position] : meet_key_) {
    // The placement and fit mapCanDrawPair's memo holds, made again for
    // its profile (asked for a few lights, only past the target).
    const LightOnSurface p = placementOn(w.s, l);
    const double u = checkedU(p);
    const Mix lattice = latticeMix(nearestLatticePoint(p.mix, steps), steps);
    met[size_t(count++)] = {seenFitProfile(p.mix, lattice, fitLattice(p.mix, lattice, u), u, p.brightness * w.base_color,
                                           seenDim(w.s, p.dim)),
                            p.q, p.h};
  }
  // Each cell of a kMeetingGrid square grid of (a, b), every light at the
  // u its cell spans (its centre's distance from the foot, give or take
  // the cell's half diagonal): the most over the cell, summed.
  const Quad& q = scene_.surfaces[size_t(w.s)].quad;
  const glm::dvec3 du = q.u / double(kMeetingGrid), dv = q.v / double(kMeetingGrid);
  const double half = 0.5 * std::max(glm::length(du + dv), glm::length(du - dv));
  double worst = 0;
  for (int i = 0; i < kMeetingGrid; ++i)
    for (int j = 0; j < kMeetingGrid; ++j) {
      const glm::dvec3 x = q.origin + (i + 0.5) * du + (j + 0.5) * dv;
      glm::dvec3 sum(0);
      for (int m = 0; m < count; ++m) {
        const double r = glm::length(x - met[size_t(m)].foot), h = met[size_t(m)].h;
        sum += met[size_t(m)].profile.within((r - half) / h, (r + half) / h);
      }
      worst = std::max(worst, maxChannel(sum));
    }
  memo.epoch = lights_epoch_, memo.albedo = w.base_color, memo.key = meet_key_, memo.levels = 255.0 * worst;
  return memo.levels;
}

void Planner::pack(SurfaceWork& w, const PixelBox* region) {
  SurfacePlan& sp = plan_.surfaces[w.s];
  const bool curved = w.curved;
  const bool all_per_pixel = w.all_per_pixel, maps_per_pixel = w.maps_per_pixel,
             curved_per_pixel = w.curved_per_pixel;
  const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
  const int radial_slots = std::min(K, kMaxRadialSlots);
  const double albedo = w.albedo;
  std::vector<PlannedLight>& out = plan_.lights;
  // Pack: per method, spots first, each in Morton order of the footprint
  // centre (neighbours together, so clipped passes stay small).
  const auto passOf = [&](const Candidate& c) {
    return all_per_pixel || (maps_per_pixel && c.pass == PassKind::map) || (curved_per_pixel && c.pass != PassKind::map)
               ? PassKind::pixel
               : c.pass;
  };
  // Split passes (auto; docs/planner.md, "Split passes"): a map pass of k
  // lights covers its lights' box and fetches k maps on each of its
  // fragments. Where lights lie apart (Morton neighbours whose footprints
  // barely meet), one pass each fetches one map a fragment over its own
  // footprint: 32 lights over a floor took 2.0 unlit frames drawn one a
  // pass, 2.7 seven a pass. A light starts a pass of its own where that
  // costs less by the profile than adding it to the pass before, within the
  // passes the budget leaves and the rounding the estimate allows.
  const Surface& surface = scene_.surfaces[w.s];
  int splits = 0;  // map passes past the packed count that splits may add
  const PixelBox clip = region ? *region : w.window;
  const QuadPixelBoxes boxOf(camera_, desc_.width, desc_.height, surface.quad);
  if (splitAllowed() && desc_.clip && !curved && !all_per_pixel && !maps_per_pixel &&
      !surface.mesh && surface.planar && w.in_front && !clip.empty() && std::isfinite(w.levels_but_rounding)) {
    const int planned = passesFor(w.taken, false), merge = w.merged > 0 ? 1 : 0;
    splits = std::max(0, w.budget - planned);
    const double allowed = std::max(desc_.error_target, sp.estimated_error);
    while (splits > 0 && w.levels_but_rounding >= 0 &&
           wholeLevels(w.levels_but_rounding + roundingLevels(planned + splits + merge)) > allowed)
      --splits;
  }
  const CostProfile& costs = desc_.costs;
  // A pass priced as plannedCost prices it: the first folds into the base
  // pass where it covers kFoldArea (its maps' fetches over the whole
  // region, no pass or blend of its own). A split must save a tenth of the
  // pass's cost: seed 5005's floor, split where the profile saw 8% saved
  // (a folded pass's fetches traded for a blended pass, which the profile
  // prices low), took 0.5 ms more on llvmpipe, its fragments from 0.41 to
  // 0.76 M.
  const auto passCost = [&](const PixelBox& box, glm::dvec2 lo, glm::dvec2 hi, double fetches, bool first) {
    const bool folds = first && w.merged == 0 && foldsIntoBase(region != nullptr, box, clip, hi - lo);
    if (folds) return clip.area() * fetches * costs.fetch_ns;
    return (costs.pass_us + costs.draw_us) * 1e3 + box.area() * (costs.blend_ns + fetches * costs.fetch_ns);
  };
  const auto cheaperApart = [&](const PlannedPass& p, const PixelBox& p_box, const Candidate& c, bool spot, bool first) {
    PixelBox both, own;
    const glm::dvec2 lo = glm::min(p.lo, c.lo), hi = glm::max(p.hi, c.hi);
    if (!boxOf(lo, hi, both) || !boxOf(c.lo, c.hi, own)) return false;
    const double fetches = p.count + p.spots, its = spot ? 2.0 : 1.0;
    const double together = passCost(intersect(both, clip), lo, hi, fetches + its, first);
    const double apart = passCost(intersect(p_box, clip), p.lo, p.hi, fetches, first) +
                         passCost(intersect(own, clip), c.lo, c.hi, its, false);
    return apart < (1 - kSplitSaving) * together;
  };
  for (const PassKind m : {PassKind::map, PassKind::radial, PassKind::volume, PassKind::pixel}) {
    std::vector<int>& idx = group_;
    auto mid = std::partition(idx.begin(), idx.end(), [&](int i) { return passOf(candidates_[i]) == m; });
    if (mid == idx.begin()) continue;
    const bool pixel = m == PassKind::pixel;
    const auto spotOf = [&](int i) { return !pixel && candidates_[i].spot; };
    // Spots first, then by Morton key and light: one 64-bit key each (a
    // light's index is below 2^31), sorted without reading the candidates.
    pack_keys_.clear();
    for (auto it = idx.begin(); it != mid; ++it) {
      const Candidate& c = candidates_[*it];
      pack_keys_.push_back({std::uint64_t(spotOf(*it) ? 0 : 1) << 63 | std::uint64_t(c.key) << 31 | std::uint64_t(c.light), *it});
    }
    std::sort(pack_keys_.begin(), pack_keys_.end(), [](const PackKey& a, const PackKey& b) { return a.key < b.key; });
    for (std::size_t k = 0; k < pack_keys_.size(); ++k) idx[k] = pack_keys_[k].index;
    const int n = int(mid - idx.begin());
    const int slots = pixel ? R : m == PassKind::map ? K : radial_slots;
    // Split only while the passes made, the one split off and those the
    // lights after it need stay within the packed count and `splits`.
    int left_spots = 0, made = 0;
    for (int i = 0; i < n; ++i) left_spots += spotOf(idx[i]);
    const int most = packedPasses(left_spots, n - left_spots, slots) + splits;
    const int per_spots = std::min(slots / 2, kMaxSpotsPerPass);
    PlannedPass pass;
    PixelBox pass_box;
    int used = 0;
    const auto flush = [&] {
      if (pass.count == 0) return;
      if (!desc_.clip || curved) pass.lo = glm::dvec2(0), pass.hi = glm::dvec2(1);
      plan_.passes.push_back(pass);
      pass.count = 0;
    };
    for (int i = 0; i < n; ++i) {
      const Candidate& c = candidates_[idx[i]];
      const int need = pixel ? 1 : c.slots();
      if (pass.count > 0 && (used + need > slots || (spotOf(idx[i]) && pass.spots == per_spots))) flush(), ++made;
      if (pass.count > 0 && splits > 0 && m == PassKind::map &&
          made + 1 + packedPasses(left_spots, n - i - left_spots, slots) <= most &&
          cheaperApart(pass, pass_box, c, spotOf(idx[i]), made == 0))
        flush(), ++made;
      left_spots -= spotOf(idx[i]);
      if (pass.count == 0) {
        pass = {};
        pass.kind = m;
        pass.first = int(out.size());
        pass.lo = glm::dvec2(1), pass.hi = glm::dvec2(0);
        used = 0;
      }
      out.push_back({c.light, w.weightOf(c.peak), c.window > 0 ? float(-c.window) : 0.f});
      pass.lo = glm::min(pass.lo, c.lo);
      pass.hi = glm::max(pass.hi, c.hi);
      if (splits > 0 && !boxOf(pass.lo, pass.hi, pass_box)) splits = 0;
      ++pass.count;
      pass.spots += spotOf(idx[i]);
      used += need;
    }
    flush();
    idx.erase(idx.begin(), mid);
  }
  sp.pass_count = int(plan_.passes.size()) - sp.first_pass;
  if (sp.kind != PassKind::merged && sp.pass_count > 0) sp.kind = plan_.passes[sp.first_pass].kind;
  sp.error_bound = 255.0 * albedo * w.left_out;
}

bool Planner::tilesWanted(const SurfaceWork& w) const {
  // Tiles are cut in the window, where their scissor boxes can meet without
  // overlapping: boxes of (a, b) rectangles would overlap (a rectangle seen
  // in perspective is a trapezoid), and add a light two tiles share twice.
  const Surface& surface = scene_.surfaces[w.s];
  if (!desc_.tiles || !desc_.clip || w.curved || surface.mesh || !surface.planar) return false;
  if (!w.in_front || w.window.empty()) return false;
  // More than one pass of lights once the merge has taken its own.
  const bool merges = merge_ok_[w.s] && desc_.method != Method::multi;
  // Past kMaxMergedLights the merge takes no more (choose): the rest
  // are drawn, so they count (tile_small_2000 once its lights stop moving).
  int slots = 0, merged = 0;
  for (const Candidate& c : candidates_) {
    if (merges && merged < kMaxMergedLights && mergeable(c, w.albedo)) {
      ++merged;
      continue;
    }
    slots += c.pass == PassKind::pixel ? 1 : c.slots();
    if (slots > desc_.lights_per_pass) return true;
  }
  return false;
}

// Passes of K slots in Morton order over the tile: a pass's k lights lie
// in about k / n of it, and their footprints reach past that by their
// size, so a pass covers about (sqrt(A k / n) + sqrt(F / n))^2 of the
// tile's A pixels (F: the footprints' pixels in all), at most A. Each pass
// costs a draw, a blended fragment per pixel and its k lights on each.
double Planner::tileCost(const PixelBox& box, double footprints, int slots, int budget) const {
  if (slots == 0) return 0;
  const int passes = (slots + desc_.lights_per_pass - 1) / desc_.lights_per_pass;
  const double area = box.area(), k = double(slots) / passes;
  const double side = std::sqrt(area * k / slots) + std::sqrt(footprints / slots);
  const double fragments = std::min(area, side * side);
  const CostProfile& c = desc_.costs;
  const double packed = passes * ((c.pass_us + c.draw_us) * 1e3 + fragments * (c.blend_ns + k * c.fetch_ns));
  // auto splits passes (pack): at best, within the budget, each light a
  // pass over its own footprint.
  if (!splitAllowed() || slots > budget) return packed;
  return std::min(packed, tileSplitCost(box, footprints, slots));
}

double Planner::tileSplitCost(const PixelBox& box, double footprints, int slots) const {
  const CostProfile& c = desc_.costs;
  return slots * (c.pass_us + c.draw_us) * 1e3 + std::min(footprints, slots * box.area()) * (c.blend_ns + c.fetch_ns);
}

// Tile: the surface's window box, halved (both sides, or the long one)
// breadth first while the halves' lights cost less than the whole's; a
// light goes to every tile its footprint's box meets.
//
// A node's cost needs two sums over the lights' boxes: the slots of those
// that meet it and the pixels they cover in it. BoxSums reads both in O(1)
// a node from tables over the coordinates a cut can take, so no node holds
// a list of lights (20 000 lights' 651 nodes held 245 000 entries a frame);
// each light then goes to the leaves its box meets.
namespace {

// Every halving of [lo, hi) down to kMinTilePixels, depth cuts deep: the
// coordinates a node's cut can take on one axis (a node cut on the other
// axis alone keeps its interval on this one), sorted, with lo and hi.
void halvings(std::vector<int>& out, int lo, int hi, int depth) {
  if (depth >= kMaxTileDepth || hi - lo < 2 * kMinTilePixels) return;
  const int mid = lo + (hi - lo) / 2;
  out.push_back(mid);
  halvings(out, lo, mid, depth + 1);
  halvings(out, mid, hi, depth + 1);
}
void cutsOf(std::vector<int>& cuts, int lo, int hi) {
  cuts.assign({lo, hi});
  halvings(cuts, lo, hi, 0);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
}

}  // namespace

void Planner::tile(SurfaceWork& w) {
  const Quad& quad = scene_.surfaces[w.s].quad;
  const PixelBox& all = w.window;  // tilesWanted: in front
  boxes_.assign(candidates_.size(), PixelBox{});
  cutsOf(cut_x_, all.x0, all.x1);
  cutsOf(cut_y_, all.y0, all.y1);
  box_sums_.reset(cut_x_, cut_y_);
  int root_slots = 0;
  const QuadPixelBoxes boxOf(camera_, desc_.width, desc_.height, quad);
  for (size_t i = 0; i < candidates_.size(); ++i) {
    const Candidate& c = candidates_[i];
    if (c.light < 0) continue;  // merged
    PixelBox b;
    if (!boxOf(c.lo, c.hi, b)) b = all;
    b = intersect(b, all);
    boxes_[i] = b;
    if (b.empty()) continue;  // off the window
    root_slots += c.slots();
    box_sums_.add(b, c.slots());
  }
  box_sums_.finish();
  const int nx = box_sums_.cutsX(), ny = box_sums_.cutsY();
  struct Node {
    PixelBox box;
    BoxSums::Cell cell;  // its box's cuts
    int depth = 0;
    double cost = 0;  // tileCost of its box and lights
    int slots = 0;    // its lights' slots
  };
  const auto costOf = [&](const Node& n) {
    return tileCost(n.box, double(box_sums_.pixelsCovered(n.cell)), n.slots, w.budget);
  };
  std::vector<Node> open;
  std::vector<Node> leaf_nodes;
  Node root{all, {0, nx - 1, 0, ny - 1}, 0, 0, root_slots};
  root.cost = costOf(root);
  open.push_back(root);
  for (size_t next = 0; next < open.size(); ++next) {
    const Node node = open[next];
    const PixelBox& b = node.box;
    const int width = b.x1 - b.x0, height = b.y1 - b.y0;
    const int slots = node.slots;
    const bool cut_x = width >= 2 * kMinTilePixels && 2 * width >= height;
    const bool cut_y = height >= 2 * kMinTilePixels && 2 * height >= width;
    const std::size_t pending = open.size() - next - 1;
    if (slots <= desc_.lights_per_pass || node.depth >= kMaxTileDepth || !(cut_x || cut_y) ||
        leaf_nodes.size() + pending + 4 > kMaxTiles) {
      leaf_nodes.push_back(node);
      continue;
    }
    const int mx = cut_x ? b.x0 + width / 2 : b.x1, my = cut_y ? b.y0 + height / 2 : b.y1;
    const int jm = box_sums_.cutAtOrBelowX(mx), lm = box_sums_.cutAtOrBelowY(my);  // both are cuts
    Node kids[4];
    int count = 0;
    for (int xi = 0; xi < 2; ++xi)
      for (int yi = 0; yi < 2; ++yi) {
        const int x0 = xi ? mx : b.x0, x1 = xi ? b.x1 : mx, y0 = yi ? my : b.y0, y1 = yi ? b.y1 : my;
        if (!(x1 > x0 && y1 > y0)) continue;
        Node& k = kids[count++];
        k.box = PixelBox{x0, y0, x1, y1};
        k.cell = {xi ? jm : node.cell.j0, xi ? node.cell.j1 : jm, yi ? lm : node.cell.l0, yi ? node.cell.l1 : lm};
      }
    double split = 0;
    int most = 0;  // the most slots in a half
    for (int k = 0; k < count; ++k) {
      kids[k].slots = int(box_sums_.weightMeeting(kids[k].cell));
      most = std::max(most, kids[k].slots);
      kids[k].cost = costOf(kids[k]);
      split += kids[k].cost;
    }
    // Cut where it pays, or where the tile's lights pass its budget and each
    // half holds a tenth fewer (lights that all cover all of it fade either
    // way; in perspective most of a tile's lights may crowd into one half).
    // Under auto, also where its lights would cost less a pass each (pack's
    // split passes) than packed, but pass the budget so: the cuts bring
    // them within it (32 lights over a floor drawn so took 2.0 unlit
    // frames, packed 2.7).
    const bool over_budget =
        (slots + desc_.lights_per_pass - 1) / desc_.lights_per_pass > w.budget ||
        (splitAllowed() && slots > w.budget &&
         tileSplitCost(b, double(box_sums_.pixelsCovered(node.cell)), slots) < node.cost);
    if (!(split < node.cost) && !(over_budget && 10 * most <= 9 * slots)) {
      leaf_nodes.push_back(node);
      continue;
    }
    for (int k = 0; k < count; ++k) kids[k].depth = node.depth + 1, open.push_back(kids[k]);
  }
  // Each light to the leaves its box meets, in the candidates' order: the
  // leaves cover the root's cells (between coordinates) without overlap.
  // The leaves' lists keep their storage from frame to frame.
  leaf_of_cell_.assign(std::size_t(nx) * std::size_t(ny), -1);
  leaves_.resize(leaf_nodes.size());
  leaf_cells_.resize(leaf_nodes.size());
  for (size_t n = 0; n < leaf_nodes.size(); ++n) {
    const Node& node = leaf_nodes[n];
    leaves_[n].box = node.box;
    leaves_[n].lights.clear();
    leaf_cells_[n] = node.cell;
    for (int j = node.cell.j0; j < node.cell.j1; ++j)
      for (int l = node.cell.l0; l < node.cell.l1; ++l) leaf_of_cell_[std::size_t(j) * ny + l] = int(n);
  }
  // A light whose footprint's box meets a tile but whose disc does not (a
  // box's corners) lights none of it: left out of that tile.
  const SurfaceFrame& f = own_.surfaceFrame(size_t(w.s));
  const auto inPlane = [&](const glm::dvec3& p) { return glm::dvec2(glm::dot(p - f.origin, f.e_s), glm::dot(p - f.origin, f.e_t)); };
  // Each leaf's tile in the plane, set up once for its many discs (one whose
  // corners' rays miss the plane keeps every light its box meets).
  std::vector<LeafInPlane>& in_plane = leaf_in_plane_;
  in_plane.assign(leaves_.size(), LeafInPlane{});
  for (size_t n = 0; n < leaves_.size(); ++n) {
    LeafInPlane& t = in_plane[n];
    glm::dvec2 corners[4];
    if (!tileInPlane(leaves_[n].box, f, corners, inPlane)) continue;
    t.seen = true;
    t.lo = t.hi = corners[0];
    for (const glm::dvec2& p : corners) t.lo = glm::min(t.lo, p), t.hi = glm::max(t.hi, p);
    // The corners' mean is inside the (convex) tile: a disc that holds it
    // meets the tile (short of r by a margin, for rounding).
    t.mid = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
    t.edges = QuadEdges(corners);
  }
  // Each light to the leaves that its box meets and its disc reaches, in the
  // candidates' order. One pass over the lights, each tested against its few
  // leaves while its disc is at hand: a second pass over each leaf's lists
  // read the discs in scattered order, most of tile()'s time for 20 000.
  const glm::dvec2 foot_origin = inPlane(quad.origin);
  const glm::dvec2 foot_u(glm::dot(quad.u, f.e_s), glm::dot(quad.u, f.e_t)), foot_v(glm::dot(quad.v, f.e_s), glm::dot(quad.v, f.e_t));
  for (size_t i = 0; i < candidates_.size(); ++i) {
    const PixelBox& b = boxes_[i];
    if (b.empty()) continue;  // merged or off the window
    const Candidate& c = candidates_[i];
    // Its disc: centre in the plane and radius (infinite: it meets every tile).
    const bool finite = c.light >= 0 && std::isfinite(c.reach);
    // The centre from its foot's (a, b), which the candidate holds: the
    // light's position is a scattered read in rank order.
    glm::dvec2 centre(0);
    double r = 0;
    if (finite) {
      centre = foot_origin + c.ab.x * foot_u + c.ab.y * foot_v;
      r = c.discRadius() * (1 + 1e-9) + 1e-12;
    }
    const int ja = box_sums_.cutAtOrBelowX(b.x0), jb = box_sums_.cutAtOrBelowX(b.x1 - 1);
    const int la = box_sums_.cutAtOrBelowY(b.y0), lb = box_sums_.cutAtOrBelowY(b.y1 - 1);
    // The leaves its cells meet, each once: down a column of cells a leaf
    // is skipped past, and it is taken in the first column of the box's
    // that it spans.
    for (int j = ja; j <= jb; ++j)
      for (int l = la; l <= lb;) {
        const int leaf = leaf_of_cell_[std::size_t(j) * ny + l];
        const BoxSums::Cell& cell = leaf_cells_[std::size_t(leaf)];
        l = cell.l1;
        if (j != std::max(ja, cell.j0)) continue;
        const LeafInPlane& t = in_plane[std::size_t(leaf)];
        if (finite && t.seen) {
          // Further than r from the tile's box: off the tile (most of a
          // tile's lights reach it, and pass on to the exact test).
          const double ox = std::max({t.lo.x - centre.x, centre.x - t.hi.x, 0.0});
          const double oy = std::max({t.lo.y - centre.y, centre.y - t.hi.y, 0.0});
          if (ox * ox + oy * oy > r * r) continue;
          const double tx = centre.x - t.mid.x, ty = centre.y - t.mid.y;
          if (!(tx * tx + ty * ty <= r * r * (1 - 1e-9)) && !t.edges.meetDisc(centre, r)) continue;
        }
        leaves_[std::size_t(leaf)].lights.push_back(int(i));
      }
  }
}

bool Planner::batchable(const SurfaceWork& w) const {
  if (!desc_.batches || desc_.method != Method::automatic || w.curved || w.all_per_pixel) return false;
  // Its map point lights in the batch, the rest (spots, lights per pixel)
  // in passes beside it, within the budget the batch leaves.
  int lights = 0, rest = 0;
  for (const Candidate& c : candidates_) {
    if (c.light < 0) continue;  // merged
    (inBatch(c) ? lights : rest) += 1;
  }
  return lights > 0 && (rest == 0 || w.budget >= 2);
}

double Planner::batchCost() const {
  // Priced as passes are (passesCostAt): its quads' fragments (the
  // footprints' window boxes, from tile), each a light added into the light
  // buffer (buffer_light_ns: half floats blend slower than 8 bits); a
  // draw a map (guessed: one per kBatchLightsPerMap lights, at most
  // kBatchMaps); and two passes, the light buffer's clear and the one that
  // adds albedo x E over the quads' union box, two fetches a fragment.
  const CostProfile& c = desc_.costs;
  int lights = 0;
  double footprints = 0;
  PixelBox lit{desc_.width, desc_.height, 0, 0};  // the boxes' union
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    if (candidates_[i].light < 0 || !inBatch(candidates_[i])) continue;
    ++lights;
    const PixelBox& b = boxes_[i];
    if (b.empty()) continue;
    footprints += b.area();
    lit = {std::min(lit.x0, b.x0), std::min(lit.y0, b.y0), std::max(lit.x1, b.x1), std::max(lit.y1, b.y1)};
  }
  const double draws = std::min(kBatchMaps, std::ceil(lights / kBatchLightsPerMap));
  return footprints * c.buffer_light_ns + draws * c.draw_us * 1e3 + 2 * (c.pass_us + c.draw_us) * 1e3 +
         lit.area() * (c.blend_ns + 2 * c.fetch_ns);
}

double Planner::plannedCost(const SurfaceWork& w, int first) const {
  // Each pass over its clip box (its lights' footprints in its tile), as
  // the renderer draws it. A tile's first pass that covers kFoldArea of it
  // is drawn with the base (Planned::draw): only its lights' fetches over
  // the tile, no pass or blend of its own.
  const CostProfile& c = desc_.costs;
  const QuadPixelBoxes boxOf(camera_, desc_.width, desc_.height, scene_.surfaces[w.s].quad);
  const SurfacePlan& sp = plan_.surfaces[w.s];
  const bool merged = sp.kind == PassKind::merged;
  double cost = sp.tile_count * c.draw_us * 1e3;  // a tiled base pass draws once a tile
  for (std::size_t i = std::size_t(first); i < plan_.passes.size(); ++i) {
    const PlannedPass& p = plan_.passes[i];
    if (p.kind == PassKind::merged || p.kind == PassKind::batch) continue;  // priced apart (batchCost)
    PixelBox b;
    if (!boxOf(p.lo, p.hi, b)) b = w.window;
    const PlannedTile* tile = p.tile >= 0 ? &plan_.tiles[std::size_t(p.tile)] : nullptr;
    if (tile) b = intersect(b, tile->box);
    const double per_fragment = p.kind == PassKind::pixel ? c.pixel_fragment_ns + p.count * c.pixel_light_ns
                                                          : (p.count + p.spots) * c.fetch_ns;
    // Untiled (one leaf), the surface's first pass folds where its (a, b)
    // extent covers kFoldArea of the quad, over the surface's window box.
    const bool first = tile ? tile->first_pass == int(i) : int(i) == sp.first_pass;
    const PixelBox& region = tile ? tile->box : w.window;
    if (first && !merged && foldsIntoBase(tile != nullptr, b, region, p.hi - p.lo))
      cost += region.area() * per_fragment;
    else
      cost += (c.pass_us + c.draw_us) * 1e3 + b.area() * (c.blend_ns + per_fragment);
  }
  return cost;
}

double Planner::batchLeftOver() const {
  double left_over = 0;
  for (const Candidate& c : candidates_)
    if (c.light >= 0 && inBatch(c)) left_over += mapLeftOver(c);
  return left_over;
}

double Planner::batchEstimate(const SurfaceWork& w) const {
  // None fades. What it misses (as estimate's): the maps' left-overs, one
  // 8-bit rounding for the batch and one for a merge, the merge's texels
  // and the cut tails. The light buffer's half floats sum the quads (the
  // 20 000-light growth scene measured within a level of the summed
  // reference: docs/planner.md, "Batches").
  const double left_over = batchLeftOver();
  const int passes = 1 + (w.merged > 0 ? 1 : 0);
  const double merge = mergeMisses(w);
  return wholeLevels(255.0 * w.albedo * (left_over + w.tails) + merge + 0.5 * std::sqrt(double(passes)));
}

void Planner::batch(SurfaceWork& w) {
  SurfacePlan& sp = plan_.surfaces[w.s];
  // The lights the batch cannot take (spots, lights per pixel) first, in
  // passes of their own under the budget less the batch's pass, faded,
  // estimated and packed as an untiled surface's; the first of them may
  // fold into the base pass.
  batch_rest_.clear();
  for (const Candidate& c : candidates_)
    if (c.light >= 0 && !inBatch(c)) batch_rest_.push_back(c);
  SurfaceWork t = w;
  double rest_error = 0;
  if (!batch_rest_.empty()) {
    t.budget = w.budget - 1;
    std::swap(candidates_, batch_rest_);
    fade(t);
    estimate(t);
    pack(t);
    std::swap(candidates_, batch_rest_);
    rest_error = sp.estimated_error;
  }
  PlannedPass pass;
  pass.kind = PassKind::batch;
  pass.first = int(plan_.lights.size());
  pass.lo = glm::dvec2(1), pass.hi = glm::dvec2(0);
  for (const Candidate& c : candidates_) {
    if (c.light < 0 || !inBatch(c)) continue;  // merged, or in a pass
    plan_.lights.push_back({c.light, 1.f, 0.f, c.lo, c.hi});
    pass.lo = glm::min(pass.lo, c.lo), pass.hi = glm::max(pass.hi, c.hi);
    ++pass.count;
  }
  plan_.passes.push_back(pass);
  if (batch_rest_.empty()) {
    sp.estimated_error = batchEstimate(w);
    sp.faded_count = 0;
  } else {
    // The passes' estimate (their tails, merge and roundings) plus the
    // batch's maps' left-overs and its own rounding: floor(x + y) + 1 <=
    // floor(x) + 1 + ceil(y), so never below the sum's.
    sp.estimated_error = rest_error + std::ceil(255.0 * w.albedo * batchLeftOver() + 0.5);
  }
  sp.pass_count = int(plan_.passes.size()) - sp.first_pass;
  sp.kind = w.merged > 0 ? PassKind::merged : PassKind::batch;
  sp.tile_count = 0;
  sp.error_bound = 255.0 * w.albedo * t.left_out;
}

bool Planner::seenCorners(const PixelBox& box, int s, glm::dvec3* corners) const {
  const SurfaceFrame& f = own_.surfaceFrame(size_t(s));
  const auto inPlane = [&](const glm::dvec3& p) { return glm::dvec2(glm::dot(p - f.origin, f.e_s), glm::dot(p - f.origin, f.e_t)); };
  glm::dvec2 seen[4];
  if (!tileInPlane(box, f, seen, inPlane)) return false;
  for (int k = 0; k < 4; ++k) corners[k] = f.origin + seen[k].x * f.e_s + seen[k].y * f.e_t;
  return true;
}

template <class InPlane>
bool Planner::tileInPlane(const PixelBox& box, const SurfaceFrame& f, glm::dvec2* corners, const InPlane& inPlane) const {
  // Each corner's view ray, met with the surface's plane in front of the eye.
  const glm::dvec2 px[4] = {{box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1}, {box.x0, box.y1}};
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 ndc(px[i].x / desc_.width * 2 - 1, px[i].y / desc_.height * 2 - 1);
    const glm::dvec4 a = camera_.inv_view_proj * glm::dvec4(ndc, -1, 1), b = camera_.inv_view_proj * glm::dvec4(ndc, 1, 1);
    if (!(a.w != 0 && b.w != 0)) return false;
    const glm::dvec3 near = glm::dvec3(a) / a.w, dir = glm::dvec3(b) / b.w - near;
    const double denom = glm::dot(f.n, dir);
    const double t = denom != 0 ? glm::dot(f.n, f.origin - near) / denom : -1;
    if (!(t >= 0 && std::isfinite(t))) return false;
    corners[i] = inPlane(near + t * dir);
  }
  return true;
}

// A tile's share of choose: auto's lights there all per pixel where that
// costs less than their map passes (the same costs as choose's, over the
// tile: the surface's base pass is drawn apart).
void Planner::tilePolicy(SurfaceWork& t, const Leaf& leaf) {
  t.all_per_pixel = false;
  const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
  // Past the budget per pixel it cannot be (a dense tile: no areas summed).
  if (desc_.method != Method::automatic || leaf.lights.empty() || (int(leaf.lights.size()) + R - 1) / R > t.budget) return;
  const double tile_area = leaf.box.area();
  int n = 0, map_slots = 0, pixel = 0;
  double area_sum = 0;
  for (size_t k = 0; k < leaf.lights.size(); ++k) {
    const Candidate& c = surface_candidates_[size_t(leaf.lights[k])];
    ++n;
    if (c.pass == PassKind::pixel)
      ++pixel;
    else
      map_slots += c.slots();
    area_sum += tile_area > 0 ? intersect(boxes_[leaf.lights[k]], leaf.box).area() / tile_area : 1.0;
  }
  const double area = area_sum / n;
  const double planned = passesCost(map_slots, K, false, tile_area, area, false) +
                         passesCost(pixel, R, true, tile_area, area, false);
  const double per_pixel = passesCost(n, R, true, tile_area, area, false);
  t.all_per_pixel = (n + R - 1) / R <= t.budget && per_pixel < planned;
}

int Planner::uniqueLights(std::vector<int>& v, std::size_t first) {
  // Marks, not a sort of every entry: 20 000 lights in a few hundred tiles
  // left tens of thousands, a tenth of the planner's frame to sort. Kept
  // ascending, as a sort and unique would leave them.
  const std::size_t nL = scene_.lights.size();
  if (light_mark_.size() != nL) light_mark_.assign(nL, 0), mark_ = 0;
  if (++mark_ == 0) std::fill(light_mark_.begin(), light_mark_.end(), 0), mark_ = 1;
  std::size_t out = first;
  for (std::size_t i = first; i < v.size(); ++i)
    if (light_mark_[size_t(v[i])] != mark_) light_mark_[size_t(v[i])] = mark_, v[out++] = v[i];
  v.resize(out);
  const std::size_t n = out - first;
  if (n * 16 >= nL) {  // many: in light order straight from the marks
    std::size_t k = first;
    for (std::size_t l = 0; l < nL; ++l)
      if (light_mark_[l] == mark_) v[k++] = int(l);
  } else {
    std::sort(v.begin() + std::ptrdiff_t(first), v.end());
  }
  return int(n);
}

// Per tile: the lights whose footprints meet it, ranked as on the surface,
// through the policy, fade, estimate and pack; the surface takes the
// worst tile's estimate and bound, and a light faded in any tile once.
void Planner::planTiles(SurfaceWork& w) {
  SurfacePlan& sp = plan_.surfaces[w.s];
  const bool split = leaves_.size() > 1;
  std::swap(candidates_, surface_candidates_);
  double estimated = 0, left_out = w.left_out;
  // A tile that some of its lights saturate draws only those (the region
  // its box sees of the plane: dropPastSaturation).
  saturated_lights_.clear();
  // Each candidate's light and peak, packed: a tile's are read in scattered
  // order, most of them only to sum or fade.
  light_of_.clear(), peak_of_.clear();
  for (const Candidate& c : surface_candidates_) light_of_.push_back(c.light), peak_of_.push_back(c.peak);
  for (Leaf& leaf : leaves_) {
    // The tile's lights are read from the surface's through leaf.lights, and
    // copied (candidates_, what fade, estimate and pack work on) only as far
    // as fade takes them: in 20 000 lights' tiles most are faded, and their
    // copies were a tenth of the planner's frame.
    const std::vector<Candidate>& all = surface_candidates_;
    candidates_.clear();
    glm::dvec3 corners[4];
    SurfaceWork t = w;
    double peaks = 0;
    bool tile_white = false;
    for (int i : leaf.lights) peaks += peak_of_[size_t(i)];
    if (maySaturate(w.s, leaf.lights.size(), peaks) && seenCorners(leaf.box, w.s, corners)) {
      for (int i : leaf.lights) candidates_.push_back(all[size_t(i)]);
      // (Beside a merge too: the merge is the surface's base pass, and a
      // white tile is added over it, Planned::drawLights.)
      if (saturatingLights(w.s, corners, whiteAllowed())) {
        tile_white = saturation_white_;
        dropUnkept(&leaf.lights, &saturated_lights_);
        t.past_saturation = true;
        t.saturation_slack = saturation_slack_;
      }
    }
    tilePolicy(t, leaf);
    // Up to and with the first light past the budget (fade's threshold).
    std::size_t end = leaf.lights.size();
    Counts taken = t.taken;
    for (std::size_t k = 0; k < end; ++k) {
      const Candidate& c = all[size_t(leaf.lights[k])];
      if (c.light >= 0 && !fitsBudget(taken, c, t)) end = k + 1;
    }
    if (candidates_.empty())
      for (std::size_t k = 0; k < end; ++k) candidates_.push_back(all[size_t(leaf.lights[k])]);
    else
      candidates_.resize(end);  // the saturation's copy, as leaf.lights
    const int first_pass = int(plan_.passes.size()), first_faded = int(plan_.faded.size());
    fade(t);
    // The rest fade wholly (weight 0), in order, as fade would have them.
    for (std::size_t k = end; k < leaf.lights.size(); ++k) {
      const std::size_t i = std::size_t(leaf.lights[k]);
      if (light_of_[i] < 0) continue;
      plan_.faded.push_back(light_of_[i]);
      t.left_out += peak_of_[i];
    }
    estimate(t);
    pack(t, &leaf.box);
    estimated = std::max(estimated, sp.estimated_error);
    left_out = std::max(left_out, t.left_out);
    if (!split) continue;
    PlannedTile pt;
    pt.box = leaf.box;
    pt.first_pass = first_pass;
    pt.pass_count = int(plan_.passes.size()) - first_pass;
    pt.lights = int(leaf.lights.size());
    pt.faded = int(plan_.faded.size()) - first_faded;
    pt.estimated_error = sp.estimated_error;
    pt.white = tile_white;
    for (int i = first_pass; i < first_pass + pt.pass_count; ++i) plan_.passes[i].tile = int(plan_.tiles.size());
    plan_.tiles.push_back(pt);
  }
  std::swap(candidates_, surface_candidates_);
  // A light faded in several tiles is one faded (surface, light) pair, and
  // one left out of any tile by its saturation counts once, as faded ones do.
  sp.faded_count = uniqueLights(plan_.faded, std::size_t(sp.first_faded));
  sp.saturated += uniqueLights(saturated_lights_, 0);
  sp.tile_count = split ? int(leaves_.size()) : 0;
  sp.estimated_error = estimated;
  sp.pass_count = int(plan_.passes.size()) - sp.first_pass;
  sp.kind = w.merged > 0 ? PassKind::merged : sp.pass_count > 0 ? plan_.passes[sp.first_pass].kind : PassKind::map;
  sp.error_bound = 255.0 * w.albedo * left_out;
}

}  // namespace lucent::render
