#include "render/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/light_math.hpp"

namespace lucent::render {

namespace {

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
// A light ranked past the budget has weight 0; lights above it reach full
// weight once their peak is (1 + kFadeBand) times the first excluded one's.
constexpr double kFadeBand = 1.0;
// auto's costs, in units of an unlit pass over the surface. Measured on
// llvmpipe (demo, 800x480: unlit 1.44 ms; reference with 1, 2, 3 lights
// 4.01, 4.91, 5.74 ms; multi 1 and 2 lights 2.41, 3.19 ms; merged / unlit
// 1.15 on goal_room_static). A first pass drawn as the base costs what it
// costs; the ambient pass it replaces is saved.
constexpr double kCostMergedDraw = 1.15;
constexpr double kCostMultiPass = 1.15, kCostMultiLight = 0.55;
constexpr double kCostReferencePass = 2.2, kCostReferenceLight = 0.6;
// auto's default target: the 99.9th percentile, in levels.
constexpr double kDefaultErrorTarget = 3;
// Light-map fit left-overs are looked up on a grid of mixes this fine.
constexpr int kFitGrid = 64;
constexpr double kFitExtent = 10;  // u over which the left-over is taken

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

int pow2Ceil(double v) {
  int p = kMinMergedSize;
  while (p < kMaxMergedSize && p < v) p *= 2;
  return p;
}

double smoothstep01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

}  // namespace

double peakOnQuad(const Light& light, const glm::dvec3& L, const Quad& quad, const SurfaceFrame& f) {
  const double h = glm::dot(f.n, L - f.origin);
  if (!(h > kMinHeight) || !std::isfinite(h)) return 0;
  const double d = glm::length(L - nearestPointOnQuad(quad, L));
  const glm::dvec3 k = light.attenuation;
  const double att = k.x + k.y * d + k.z * d * d;
  const double c = std::max({light.color.r, light.color.g, light.color.b});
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

Planner::Planner(const Scene& scene, const PlanDesc& desc) : scene_(scene), desc_(desc) {
  if (desc_.budget <= 0) desc_.budget = kDefaultBudget;
  if (desc_.lights_per_pass <= 0) desc_.lights_per_pass = kMaxMultiLights;
  desc_.lights_per_pass = std::min(desc_.lights_per_pass, kMaxMultiLights);
  if (desc_.reference_lights_per_pass <= 0) desc_.reference_lights_per_pass = kMinReferenceLightsPerPass;
  if (desc_.width <= 0) desc_.width = 800;
  if (desc_.height <= 0) desc_.height = 480;
  if (desc_.merge_budget_bytes == 0) desc_.merge_budget_bytes = kDefaultMergeBudgetBytes;
  if (desc_.merged_texel_bytes <= 0) desc_.merged_texel_bytes = 4;
  if (desc_.error_target <= 0) desc_.error_target = kDefaultErrorTarget;
  if (desc_.lattice_steps <= 0) desc_.lattice_steps = 16;
  fit_error_.assign((kFitGrid + 1) * (kFitGrid + 1), -1.f);
  if (desc_.merged_texels_per_height <= 0) desc_.merged_texels_per_height = kTexelsPerHeight;
  camera_ = cameraMatrices(scene.camera, desc_.width, desc_.height);
  eps_ = negligibleFor(scene.lights.size());
  for (const Surface& s : scene.surfaces) {
    frames_.push_back(surfaceFrame(s.quad));
    inv_gram_.push_back(quadParams(s.quad).inv_gram);
    bounds_.push_back(boundingSphere(s));
  }
  refreshLights();
  position_.resize(scene.lights.size());
  px_.resize(scene.lights.size());
  py_.resize(scene.lights.size());
  pz_.resize(scene.lights.size());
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

void Planner::refreshLights() {
  const std::vector<Light>& lights = scene_.lights;
  if (lights.size() == lights_seen_.size() &&
      std::equal(lights.begin(), lights.end(), lights_seen_.begin(), sameLight))
    return;
  const bool first = lights_seen_.empty() && reach_.empty();
  reach_.clear(), color_max_.clear(), atten_.clear(), is_spot_.clear(), is_still_.clear();
  for (const Light& l : lights) {
    reach_.push_back(influenceRadius(l, eps_));
    color_max_.push_back(std::max({l.color.r, l.color.g, l.color.b}));
    atten_.push_back(l.attenuation);
    is_spot_.push_back(l.type == LightType::spot);
    is_still_.push_back(l.is_static && !l.orbit.enabled && l.type == LightType::point);
  }
  lights_seen_ = lights;
  if (!first) mergedSizes();  // the constructor sizes them once its state is whole
}

double Planner::minMergedHeight(int s) const {
  // The lowest height over the surface of any light it would merge, over
  // the light's whole orbit (sampled).
  constexpr int kOrbitSamples = 32;
  const SurfaceFrame& f = frames_[s];
  double h_min = std::numeric_limits<double>::infinity();
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    const Light& light = scene_.lights[l];
    if (desc_.method != Method::merged && !is_still_[l]) continue;
    const int samples = light.orbit.enabled ? kOrbitSamples : 1;
    for (int k = 0; k < samples; ++k) {
      const glm::dvec3 L =
          light.orbit.enabled ? lightPositionAt(light, int(std::lround(k * light.orbit.period_frames / samples)))
                              : light.position;
      const double h = glm::dot(f.n, L - f.origin);
      if (h > kMinHeight && std::isfinite(h) && glm::length(L - centreOf(s)) <= reach_[l] + bounds_[s].second)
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
  const glm::dvec2 px(desc_.width * 0.5, desc_.height * 0.5);
  for (size_t s = 0; s < nS; ++s) {
    const Quad& q = scene_.surfaces[s].quad;
    if (!scene_.surfaces[s].planar) continue;  // lit per pixel, never merged
    const glm::dvec3 corners[4] = {q.origin, q.origin + q.u, q.origin + q.u + q.v, q.origin + q.v};
    glm::dvec2 p[4] = {};
    bool behind = false;
    int left = 0, right = 0, below = 0, above = 0;
    for (int i = 0; i < 4; ++i) {
      const glm::dvec4 c = camera_.view_proj * glm::dvec4(corners[i], 1);
      if (c.w <= 1e-9) {
        behind = true;
        continue;
      }
      p[i] = glm::dvec2(c) / c.w;
      left += p[i].x < -1, right += p[i].x > 1, below += p[i].y < -1, above += p[i].y > 1;
      p[i] = (p[i] + 1.0) * px;
    }
    SurfacePlan& sp = plan_.surfaces[s];
    if (behind) {
      // Crossing the camera plane: as large as it can be.
      sp.merged_width = sp.merged_height = kMaxMergedSize + 2;
    } else if (left == 4 || right == 4 || below == 4 || above == 4) {
      sp.merged_width = sp.merged_height = 0;  // off screen: never merged
      continue;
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
        const double texel = minMergedHeight(int(s)) / desc_.merged_texels_per_height;
        sp.merged_albedo = !mat.texture;  // base colour x E: still one fetch
        sp.merged_width = pow2Ceil(std::min(eu, glm::length(q.u) / texel)) + 2;
        sp.merged_height = pow2Ceil(std::min(ev, glm::length(q.v) / texel)) + 2;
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
    const SurfacePlan& sp = plan_.surfaces[s];
    const int w = mergedInScratch(sp) ? std::max(scratch_w, sp.merged_width) : scratch_w;
    const int h = mergedInScratch(sp) ? std::max(scratch_h, sp.merged_height) : scratch_h;
    if (total + bytes(s) + std::size_t(w) * h * 4 > desc_.merge_budget_bytes) break;
    total += bytes(s);
    scratch_w = w, scratch_h = h;
    merge_ok_[s] = true;
  }
}

const Plan& Planner::update(int frame) {
  refreshLights();
  plan_.frame = frame;
  plan_.passes.clear();
  plan_.lights.clear();
  plan_.faded.clear();
  plan_.totals = {};
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    position_[l] = lightPositionAt(scene_.lights[l], frame);
    px_[l] = position_[l].x, py_[l] = position_[l].y, pz_[l] = position_[l].z;
  }
  for (size_t s = 0; s < scene_.surfaces.size(); ++s) planSurface(int(s));
  int scratch_w = 0, scratch_h = 0;
  for (const SurfacePlan& sp : plan_.surfaces) {
    plan_.totals.passes += sp.pass_count;
    plan_.totals.faded += sp.faded_count;
    plan_.totals.max_error_bound = std::max(plan_.totals.max_error_bound, sp.error_bound);
    if (sp.method == Method::merged) {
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

double Planner::computeFitError(int i, int j) {
  const Mix m{double(i) / kFitGrid, double(j) / kFitGrid, 1.0 - double(i + j) / kFitGrid};
  const Mix lattice = latticeMix(nearestLatticePoint(m, desc_.lattice_steps), desc_.lattice_steps);
  const float e = float(fitLattice(m, lattice, kFitExtent).error);
  fit_error_[i * (kFitGrid + 1) + j] = e;
  return e;
}

double Planner::passesCost(int lights, int per_pass, double pass, double per_light, double area, bool first) {
  // Full passes of per_pass lights, then the rest in one, each over its
  // lights' footprints (about k x area of the surface). The first pass of a
  // surface without a merge is its base when it covers kFoldArea (drawn over
  // all of it); else an ambient pass (1) comes first. Closed form: this runs
  // per surface and frame.
  if (lights <= 0) return 0;
  const int full = lights / per_pass, rest = lights % per_pass;
  const auto one = [&](int k) { return std::min(1.0, k * area) * (pass + per_light * k); };
  double cost = full * one(per_pass) + (rest > 0 ? one(rest) : 0.0);
  if (first) {
    const int k = full > 0 ? per_pass : rest;
    const double f = std::min(1.0, k * area);
    cost += f >= kFoldArea ? (1 - f) * (pass + per_light * k) : 1.0;
  }
  return cost;
}

void Planner::planSurface(int s) {
  const Surface& surface = scene_.surfaces[s];
  const glm::dvec3& base_color = scene_.materials[surface.material].base_color;
  const double surface_albedo = std::max({base_color.r, base_color.g, base_color.b});
  const Quad& quad = surface.quad;
  const SurfaceFrame& f = frames_[s];
  const QuadParams qp{inv_gram_[s]};
  const glm::dvec2 radius_scale(std::sqrt(std::max(qp.inv_gram[0][0], 0.0)),
                                std::sqrt(std::max(qp.inv_gram[1][1], 0.0)));
  SurfacePlan& sp = plan_.surfaces[s];
  sp.first_pass = int(plan_.passes.size());
  sp.first_faded = int(plan_.faded.size());
  sp.pass_count = sp.faded_count = sp.reaching = 0;

  // Gather: lights in front of the plane whose influence sphere meets the quad.
  double left_out = 0;  // irradiance the plan leaves out, at most
  int below_cutoff = 0;
  candidates_.clear();
  const glm::dvec3 centre = bounds_[s].first;
  const double bound_radius = bounds_[s].second;
  // Past its reach from the quad's bounding sphere a light is below the
  // cut-off everywhere on the quad (at most eps; counted, facing or not).
  // This test rejects most pairs, so it runs first over packed arrays.
  const size_t nL = scene_.lights.size();
  int near_count = 0;
  for (size_t l = 0; l < nL; ++l) {
    const double dx = px_[l] - centre.x, dy = py_[l] - centre.y, dz = pz_[l] - centre.z;
    const double limit = reach_[l] + bound_radius;
    near_[l] = dx * dx + dy * dy + dz * dz <= limit * limit;
    near_count += near_[l];
  }
  below_cutoff += int(nL) - near_count;
  for (size_t l = 0; l < nL; ++l) {
    if (!near_[l]) continue;
    if (!surface.planar) {
      // A curved piece: every light near its bounding sphere, per pixel,
      // its peak as if head on at the sphere's nearest point.
      const double d = std::max(glm::length(position_[l] - centre) - bound_radius, 0.0);
      const glm::dvec3& k = atten_[l];
      const double att = k.x + k.y * d + k.z * d * d;
      if (color_max_[l] <= 0) continue;
      Candidate& cand = candidates_.emplace_back();
      cand.light = int(l);
      cand.peak = color_max_[l] / std::max(att, 1e-6);
      cand.curved = true;
      cand.pixel = true;
      continue;
    }
    const glm::dvec3& L = position_[l];
    const double h = glm::dot(f.n, L - f.origin);
    const double reach = reach_[l];
    if (!(h > kMinHeight) || !std::isfinite(h)) continue;  // faces away: lights nothing
    const glm::dvec2 ab = paramsOf(quad, qp, L);
    const glm::dvec2 near = glm::clamp(ab, 0.0, 1.0);
    const double d = glm::length(L - (quad.origin + near.x * quad.u + near.y * quad.v));
    if (!(d <= reach)) {
      ++below_cutoff;
      continue;
    }
    const glm::dvec3& k = atten_[l];
    const double att = k.x + k.y * d + k.z * d * d;
    const double c = color_max_[l];
    if (!(att > 0) || c <= 0) continue;
    const double peak = c * (h / std::max(d, h)) / att;
    Candidate& cand = candidates_.emplace_back();
    cand.light = int(l);
    cand.peak = peak;
    cand.ab = ab;
    cand.h = h;
    cand.pixel = is_spot_[l] || !desc_.maps;
    if (desc_.l8_maps && !cand.pixel) {
      const double brightness = c / std::max(k.x + (k.y + k.z * h) * h, 1e-12);
      cand.pixel = brightness * surface_albedo > kL8MaxBrightness;
    }
  }
  // Each light past its reach, and each tail past the cut-off: eps at most.
  left_out += eps_ * double(below_cutoff + int(candidates_.size()));
  double area_sum = 0;  // footprints' shares of the surface
  int still_count = 0;  // point lights a merge may take
  // Footprints (only now, for the lights that reach): the disc where the
  // influence sphere cuts the plane, as a rectangle of (a, b).
  for (Candidate& cand : candidates_) {
    if (cand.curved) {
      cand.lo = glm::dvec2(0), cand.hi = glm::dvec2(1);
      area_sum += 1;
      continue;
    }
    const double reach = reach_[cand.light];
    const double r = std::isfinite(reach) ? std::sqrt(std::max(reach * reach - cand.h * cand.h, 0.0)) : 1e30;
    cand.lo = glm::clamp(cand.ab - r * radius_scale, 0.0, 1.0);
    cand.hi = glm::clamp(cand.ab + r * radius_scale, 0.0, 1.0);
    cand.key = mortonKey(0.5 * (cand.lo + cand.hi));
    // For auto's costs (below), while the candidate is at hand.
    area_sum += std::min(1.0, (cand.hi.x - cand.lo.x) * (cand.hi.y - cand.lo.y));
    still_count += desc_.method == Method::merged ? !is_spot_[cand.light] : is_still_[cand.light];
  }
  sp.reaching = int(candidates_.size());
  // Rank: brightest first; ties by index, so the order is stable. When all
  // of them fit the budget the rank changes nothing, so it is skipped.
  int spot_count = 0;
  for (const Candidate& c : candidates_) spot_count += c.pixel;
  {
    const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
    const int points = int(candidates_.size()) - spot_count;
    const bool all_fit = (points + K - 1) / K + (spot_count + R - 1) / R <= desc_.budget - 1;
    if (!all_fit || merge_ok_[s])
      std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
        return a.peak != b.peak ? a.peak > b.peak : a.light < b.light;
      });
  }

  // auto: the surface's lights all per pixel, when that is cheaper than
  // merging the static ones and packing the rest (see kCost*).
  const auto mergeable = [&](const Candidate& c) { return desc_.method == Method::merged || is_still_[c.light]; };
  bool all_per_pixel = !surface.planar;
  if (desc_.method == Method::automatic && !candidates_.empty() && surface.planar) {
    const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
    const int n = int(candidates_.size()), still = still_count;
    const double area = area_sum / n;  // mean footprint share: passes are clipped to them
    const bool merges = merge_ok_[s] && still > 0;
    const int points = n - spot_count - (merges ? still : 0);
    const double planned = (merges ? kCostMergedDraw : 0.0) +
                           passesCost(points, K, kCostMultiPass, kCostMultiLight, area, !merges) +
                           passesCost(spot_count, R, kCostReferencePass, kCostReferenceLight, area, !merges && points == 0);
    const double per_pixel = passesCost(n, R, kCostReferencePass, kCostReferenceLight, area, true);
    all_per_pixel = (n + R - 1) / R <= desc_.budget && per_pixel < planned;
  }

  // Merge: static lights in auto, every light in merged, within the budgets.
  const bool can_merge = merge_ok_[s] && desc_.method != Method::multi && !all_per_pixel;
  int merged = 0;
  if (can_merge) {
    PlannedPass pass;
    pass.method = Method::merged;
    pass.first = int(plan_.lights.size());
    for (Candidate& c : candidates_) {
      // auto merges static point lights; a spot's cone edge is a step that a
      // texel grid blurs, so its spots stay per pixel (reference passes).
      if (!mergeable(c) || merged == kMaxMergedLights) continue;
      plan_.lights.push_back({c.light, 1.f});
      c.light = -1 - c.light;  // taken
      ++merged;
    }
    pass.count = merged;
    if (merged > 0) plan_.passes.push_back(pass);
    double peak = std::max({scene_.ambient.r, scene_.ambient.g, scene_.ambient.b});
    for (const Candidate& c : candidates_)
      if (c.light < 0) peak += c.peak;
    const glm::dvec3 base = scene_.materials[surface.material].base_color;
    sp.merged_peak = peak * (sp.merged_albedo ? std::max({base.r, base.g, base.b}) : 1.0);
  }
  sp.method = merged > 0 ? Method::merged : Method::multi;
  const int budget = desc_.budget - (merged > 0 ? 1 : 0);

  // The rest in rank order while the passes they need fit the budget.
  const int K = desc_.lights_per_pass, R = desc_.reference_lights_per_pass;
  int points = 0, spots = 0;
  double threshold = 0;  // peak of the first light left out
  group_.clear();
  for (Candidate& c : candidates_) {
    if (c.light < 0) continue;
    const bool spot = c.pixel;
    const int p = points + (spot ? 0 : 1), q = spots + (spot ? 1 : 0);
    if ((all_per_pixel ? (p + q + R - 1) / R : (p + K - 1) / K + (q + R - 1) / R) > budget) {
      threshold = c.peak;
      break;
    }
    points = p, spots = q;
    group_.push_back(int(&c - candidates_.data()));
    c.in = true;
  }
  // Fade: weight 0 at the threshold, 1 from (1 + band) x threshold; it is a
  // continuous function of continuously moving peaks, so nothing pops.
  std::vector<PlannedLight>& out = plan_.lights;
  auto weightOf = [&](double peak) {
    return threshold > 0 ? float(smoothstep01((peak / threshold - 1) / kFadeBand)) : 1.f;
  };
  for (const Candidate& c : candidates_) {
    if (c.light < 0) continue;
    const double w = c.in ? weightOf(c.peak) : 0.0;
    if (w < 1) {
      plan_.faded.push_back(c.light);
      left_out += (1 - w) * c.peak;
    }
  }
  sp.faded_count = int(plan_.faded.size()) - sp.first_faded;
  const double albedo = std::max({scene_.materials[surface.material].base_color.r,
                                  scene_.materials[surface.material].base_color.g,
                                  scene_.materials[surface.material].base_color.b});

  // What the passes miss besides: each light map's fit left-over times the
  // light's peak, and half a level of 8-bit rounding per additive pass,
  // growing like the root of the passes (lm_room_32 measured p99.9 6, 3, 2
  // for 32, 11, 5 passes a surface). auto draws the point lights per pixel
  // (reference passes) when multi's estimate passes the target and they fit
  // the budget so; that costs more, so only then.
  const auto rounding = [](int passes) { return 0.5 * std::sqrt(double(passes)); };
  bool points_per_pixel = all_per_pixel;
  if (all_per_pixel) {
    sp.estimated_error = rounding((points + spots + R - 1) / R);
  } else {
    double lattice = 0;
    for (int i : group_) {
      const Candidate& c = candidates_[i];
      if (c.pixel) continue;
      // The mix's grid cell, inline (this runs for every planned pair).
      const glm::dvec3& k = atten_[c.light];
      const double inv_d0 = 1.0 / (k.x + (k.y + k.z * c.h) * c.h);
      const int ci = std::min(int(k.x * inv_d0 * kFitGrid + 0.5), kFitGrid);
      const int cj = std::min(int(k.y * c.h * inv_d0 * kFitGrid + 0.5), kFitGrid - ci);
      const float e = fit_error_[ci * (kFitGrid + 1) + cj];
      lattice += c.peak * (e >= 0 ? e : computeFitError(ci, cj));
    }
    const int passes = (points + K - 1) / K + (spots + R - 1) / R + (merged > 0 ? 1 : 0);
    // An 8-bit merge holds E over a headroom of 2: a level of quantization.
    const double merge = merged > 0 && mergedInScratch(sp) ? 1.0 : 0.0;
    sp.estimated_error = 255.0 * albedo * lattice + rounding(passes) + merge;
    const int per_pixel = (points + spots + R - 1) / R;
    if (desc_.method == Method::automatic && points > 0 && sp.estimated_error > desc_.error_target &&
        per_pixel <= budget) {
      points_per_pixel = true;
      sp.estimated_error = rounding(per_pixel + (merged > 0 ? 1 : 0)) + merge;
    }
  }

  // Pack points into multi passes of K, spots into reference passes of R,
  // neighbours together (Morton order of the footprint centre).
  for (const bool spot : {false, true}) {
    std::vector<int>& idx = group_;
    const auto isSpot = [&](int i) { return points_per_pixel || candidates_[i].pixel; };
    auto mid = spot_count == 0 && !points_per_pixel ? (spot ? idx.begin() : idx.end())
                               : std::partition(idx.begin(), idx.end(), [&](int i) { return isSpot(i) == spot; });
    std::sort(idx.begin(), mid, [&](int a, int b) {
      const Candidate& ca = candidates_[a];
      const Candidate& cb = candidates_[b];
      return ca.key != cb.key ? ca.key < cb.key : ca.light < cb.light;
    });
    const int n = int(mid - idx.begin()), per = spot ? R : K;
    for (int first = 0; first < n; first += per) {
      PlannedPass pass;
      pass.method = spot ? Method::reference : Method::multi;
      pass.first = int(out.size());
      pass.lo = glm::dvec2(1), pass.hi = glm::dvec2(0);
      for (int i = first; i < std::min(n, first + per); ++i) {
        const Candidate& c = candidates_[idx[i]];
        out.push_back({c.light, weightOf(c.peak)});
        pass.lo = glm::min(pass.lo, c.lo);
        pass.hi = glm::max(pass.hi, c.hi);
      }
      pass.count = int(out.size()) - pass.first;
      if (!desc_.clip) pass.lo = glm::dvec2(0), pass.hi = glm::dvec2(1);
      plan_.passes.push_back(pass);
    }
    idx.erase(idx.begin(), mid);
  }
  sp.pass_count = int(plan_.passes.size()) - sp.first_pass;
  if (sp.method != Method::merged && sp.pass_count > 0 &&
      plan_.passes[sp.first_pass].method == Method::reference)
    sp.method = Method::reference;  // spot lights only, or points per pixel
  sp.error_bound = 255.0 * albedo * left_out;
}

}  // namespace lucent::render
