#include "gl/light_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/packing.hpp>

#include "platform/gl_alloc.hpp"
#include "platform/gl_label.hpp"
#include "model/image.hpp"

namespace lucent::render {

const char* mapFormatName(MapFormat f) {
  switch (f) {
    case MapFormat::f16: return "f16";
    case MapFormat::l8: return "l8";
    case MapFormat::automatic: return "auto";
  }
  return "?";
}

std::optional<MapFormat> parseMapFormat(std::string_view name) {
  for (MapFormat f : {MapFormat::automatic, MapFormat::l8, MapFormat::f16})
    if (name == mapFormatName(f)) return f;
  return std::nullopt;
}


Result<LightMapCache> LightMapCache::create(const Caps& caps, const LightMapDesc& in) {
  LightMapCache c;
  c.desc_ = in;
  LightMapDesc& d = c.desc_;
  if (d.lattice_steps == 0) d.lattice_steps = LightMapDesc::kDefaultSteps;
  if (d.max_u == 0) d.max_u = LightMapDesc::kDefaultMaxU;
  if (d.budget == 0) d.budget = LightMapDesc::kDefaultBudget;
  if (d.fine_budget == 0) d.fine_budget = LightMapDesc::kDefaultFineBudget;
  c.f16_available_ = caps.hasExtension("GL_OES_texture_half_float") &&
                     caps.hasExtension("GL_OES_texture_half_float_linear");
  if (d.format != MapFormat::l8) d.format = c.f16_available_ ? MapFormat::f16 : MapFormat::l8;
  if (d.size == 0) d.size = d.format == MapFormat::f16 ? LightMapDesc::kDefaultSizeF16 : LightMapDesc::kDefaultSizeL8;
  if (!isPowerOfTwo(d.size) || d.size < 8)
    return usageError("--map-size: " + std::to_string(d.size) + " is not a power of two >= 8");
  // GLES2 guarantees only 64; past the device's limit is a platform error.
  if (d.size > caps.limits.max_texture_size)
    return platformError("light map size " + std::to_string(d.size) + " exceeds GL_MAX_TEXTURE_SIZE " +
                         std::to_string(caps.limits.max_texture_size));
  c.fine_ok_ = 2 * d.size <= caps.limits.max_texture_size;
  const int points = (d.lattice_steps + 1) * (d.lattice_steps + 2) / 2;
  c.classes_ = 1 + classOf(std::max(d.max_u, LightMapDesc::kMinExtent));
  c.needed_.assign(std::size_t(points) * c.classes_ * kTiers, 0);
  c.entry_of_.assign(std::size_t(points) * c.classes_ * kTiers, -1);
  return c;
}

std::size_t LightMapCache::KeyHash::operator()(const Key& k) const {
  const std::hash<double> h;
  return h(k.wc) ^ (h(k.wl) * 31) ^ (h(k.u) * 1009) ^ (h(k.r) * 7919) ^ (h(k.g) * 104729) ^ (h(k.b) * 1299709) ^ (h(k.dim) * 15485863);
}

int LightMapCache::classOf(double u) {
  return int(std::ceil(std::log(u / LightMapDesc::kMinExtent) / std::log(LightMapDesc::kExtentRatio) - 1e-9));
}

double LightMapCache::extentOf(int k) const {
  return std::min(desc_.max_u, LightMapDesc::kMinExtent * std::pow(LightMapDesc::kExtentRatio, k));
}

LightMapCache::Use LightMapCache::useOf(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim) const {
  const Key key{mix.wc, mix.wl, needed_u, brightness.r, brightness.g, brightness.b, dim};
  if (auto it = uses_.find(key); it != uses_.end()) return it->second;
  // Orbiting lights bring new inputs every frame: the memo is bounded, so
  // a kiosk running for days does not grow it.
  if (uses_.size() >= kMaxRememberedUses) uses_.clear();
  // The coarsest lattice (1, 2, 4, ... steps, whose points are points of
  // the full one) whose nearest point's map still fits this light within
  // kShareLevels: dim lights share a few maps at the simplex' corners.
  const int steps = desc_.lattice_steps;
  LatticePoint p = nearestLatticePoint(mix, steps);
  Mix lattice = latticeMix(p, steps);
  double a = latticeFit(mix, lattice, needed_u);
  for (int coarse = 1; coarse < steps; coarse *= 2) {
    if (steps % coarse != 0) continue;
    const LatticePoint q = nearestLatticePoint(mix, coarse);
    const LatticeFit fit = fitLattice(mix, latticeMix(q, coarse), needed_u);
    if (255.0 * maxChannel(brightness) * fit.error > kShareLevels) continue;
    p = {q.i * (steps / coarse), q.j * (steps / coarse)};
    lattice = latticeMix(p, steps);
    a = fit.a;
    break;
  }
  Use use;
  use.point = latticeIndex(p, steps);
  // The map is read at a u (see latticeFit): its extent covers a needed_u.
  const double u = std::clamp(a * needed_u, LightMapDesc::kMinExtent, desc_.max_u);
  use.lo = std::clamp(classOf(u), 0, classes_ - 1);
  // Where n does not filter it and 2n does (mapFiltersAt, as mapCanDraw
  // asks), only the finer tier serves it.
  const bool fine_only = fine_ok_ && !mapFiltersAt(mix, needed_u, brightness, desc_.size, steps, dim) &&
                         mapFiltersAt(mix, needed_u, brightness, 2 * desc_.size, steps, dim);
  // Per size tier (n, n/2, n/4; 2n): the largest class whose texels stay
  // fine enough for this light (the full size, or the finer tier where it
  // alone serves, always takes the smallest class).
  for (int t = 0; t < kTiers; ++t) {
    use.hi[t] = use.lo - 1;
    if ((t == kFineTier) != fine_only) continue;
    const int n = tierSize(t);
    const auto fine = [&](int k) {
      return mapFilterLevels(lattice, extentOf(k) * n / (n - 4), n, a * needed_u, brightness, dim) <= kFilterLevels;
    };
    int hi = t == 0 || t == kFineTier || (n >= kMinSize && fine(use.lo)) ? use.lo : use.lo - 1;
    while (hi >= use.lo && hi + 1 < classes_ && extentOf(hi + 1) > extentOf(hi) && fine(hi + 1)) ++hi;
    use.hi[t] = hi;
  }
  // Where only the full size serves it, its spare: the half size at class
  // lo, if its filtering model there (at mapCanDraw's extent bound) stays
  // within kSpareLevels: a map for where the budget holds no full-size one
  // (docs/map_sizes.md, "Spare maps").
  const int half = tierSize(1);
  if (!desc_.no_spares && !fine_only && use.hi[1] < use.lo && use.hi[2] < use.lo && half >= kMinSize) {
    const double U = std::max(a * needed_u, LightMapDesc::kMinExtent) * kMapExtentRatio * half / (half - 4);
    if (mapFilterLevels(lattice, std::max(U, extentOf(use.lo) * half / (half - 4)), half, a * needed_u, brightness,
                        dim) <= kSpareLevels)
      use.spare = 1;
  }
  uses_.emplace(key, use);
  return use;
}

int LightMapCache::entryFor(const Use& u) const {
  // The smallest map that serves it (the finer tier serves alone).
  for (int t = kTiers - 1; t >= 0; --t)
    for (int k = u.lo; k <= u.hi[t]; ++k)
      if (int e = entry_of_[slotOf(u.point, k, t)]; e >= 0) return e;
  return u.spare >= 0 ? entry_of_[spareSlot(u)] : -1;
}

void LightMapCache::require(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim) {
  pending_.push_back(useOf(mix, needed_u, brightness, dim));
}

bool LightMapCache::served(const Use& u) const {
  for (int t = 0; t < kTiers; ++t)
    for (int k = u.lo; k <= u.hi[t]; ++k) {
      const std::size_t slot = slotOf(u.point, k, t);
      if (taken(slot)) return true;
    }
  return false;
}

bool LightMapCache::servedOrSpared(const Use& u) const {
  if (served(u)) return true;
  if (u.spare < 0) return false;
  return taken(spareSlot(u));
}

std::size_t LightMapCache::slotFor(const Use& u) const {
  int t = kTiers - 1;
  while (t > 0 && u.hi[t] < u.lo) --t;
  return slotOf(u.point, u.hi[t], t);
}

std::size_t LightMapCache::slotBytes(std::size_t slot) const {
  const std::size_t m = std::size_t(quadrantSide(tierSize(int(slot % kTiers))));
  return m * m * (desc_.format == MapFormat::f16 ? 2 : 1);
}

void LightMapCache::choose() {
  if (pending_.empty()) return;
  // Few maps, small ones first: per lattice point, uses by their largest
  // class; each one that no chosen map serves yet chooses the smallest
  // size tier that can, at that tier's largest class (interval stabbing,
  // optimal per tier), so one map serves every use whose range holds it.
  std::sort(pending_.begin(), pending_.end(),
            [](const Use& x, const Use& y) { return x.point != y.point ? x.point < y.point : x.hi[0] < y.hi[0]; });
  std::vector<std::size_t> fresh;  // slots chosen now
  for (const Use& u : pending_) {
    if (served(u)) continue;
    const std::size_t slot = slotFor(u);
    if (isFine(slot)) {  // charged to its own budget, not weighed below
      if (fine_bytes_ + slotBytes(slot) > desc_.fine_budget) continue;
      needed_[slot] = 1;
      fine_bytes_ += slotBytes(slot);
      continue;
    }
    needed_[slot] = 1;
    chosen_bytes_ += slotBytes(slot);
    fresh.push_back(slot);
  }
  // Over the budget: first a full-size map whose uses all have spares (or
  // another map) gives way to those spares, fewest uses per byte first: a
  // quarter of its bytes each, and the same uses drawn from maps. Then, if
  // still over, the maps that serve fewest uses per byte are dropped.
  if (chosen_bytes_ > desc_.budget) {
    const auto usersOf = [&] {
      std::unordered_map<std::size_t, std::vector<int>> users;
      for (int i = 0; i < int(pending_.size()); ++i) {
        const Use& u = pending_[i];
        for (int t = 0; t < kTiers; ++t)
          for (int k = u.lo; k <= u.hi[t]; ++k)
            if (const std::size_t slot = slotOf(u.point, k, t); needed_[slot] && entry_of_[slot] < 0)
              users[slot].push_back(i);
        if (u.spare >= 0 && needed_[spareSlot(u)] && entry_of_[spareSlot(u)] < 0) users[spareSlot(u)].push_back(i);
      }
      return users;
    };
    auto users = usersOf();
    const auto fewestFirst = [&](std::vector<std::size_t>& slots) {
      std::sort(slots.begin(), slots.end(), [&](std::size_t a, std::size_t b) {
        const double ra = double(users[a].size()) / double(slotBytes(a)),
                     rb = double(users[b].size()) / double(slotBytes(b));
        return ra != rb ? ra < rb : a < b;
      });
    };
    const auto servedBut = [&](const Use& u, std::size_t but) {
      for (int t = 0; t < kTiers; ++t)
        for (int k = u.lo; k <= u.hi[t]; ++k)
          if (const std::size_t slot = slotOf(u.point, k, t); slot != but && taken(slot))
            return true;
      return false;
    };
    fewestFirst(fresh);
    std::vector<std::size_t> spares;  // slots taken as spares now
    for (std::size_t slot : fresh) {
      if (chosen_bytes_ <= desc_.budget) break;
      if (slot % kTiers != 0) continue;
      std::vector<std::size_t> instead;
      bool all = true;
      for (int i : users[slot]) {
        const Use& u = pending_[i];
        if (servedBut(u, slot)) continue;
        if (u.spare < 0) {
          all = false;
          break;
        }
        const std::size_t spare = spareSlot(u);
        if (!taken(spare) && std::find(instead.begin(), instead.end(), spare) == instead.end())
          instead.push_back(spare);
      }
      std::size_t bytes = 0;
      for (std::size_t spare : instead) bytes += slotBytes(spare);
      if (!all || bytes >= slotBytes(slot)) continue;
      needed_[slot] = 0;
      chosen_bytes_ -= slotBytes(slot);
      for (std::size_t spare : instead) needed_[spare] = 1, spares.push_back(spare);
      chosen_bytes_ += bytes;
    }
    if (chosen_bytes_ > desc_.budget) {
      std::vector<std::size_t> left;
      for (std::size_t slot : fresh) if (needed_[slot]) left.push_back(slot);
      left.insert(left.end(), spares.begin(), spares.end());
      users = usersOf();
      fewestFirst(left);
      for (std::size_t i = 0; i < left.size() && chosen_bytes_ > desc_.budget; ++i) {
        needed_[left[i]] = 0;
        chosen_bytes_ -= slotBytes(left[i]);
      }
    }
  }
  // The uses still without a map read their spares, where the budget holds
  // them, those that serve the most uses first.
  std::unordered_map<std::size_t, int> spare_users;
  for (const Use& u : pending_)
    if (!served(u) && u.spare >= 0 && !servedOrSpared(u)) ++spare_users[spareSlot(u)];
  std::vector<std::pair<int, std::size_t>> left_over;
  for (const auto& [slot, n] : spare_users) left_over.emplace_back(-n, slot);
  std::sort(left_over.begin(), left_over.end());
  for (const auto& [n, slot] : left_over)
    if (chosen_bytes_ + slotBytes(slot) <= desc_.budget) {
      needed_[slot] = 1;
      chosen_bytes_ += slotBytes(slot);
    }
  for (const Use& u : pending_) {
    if (served(u)) continue;
    if (servedOrSpared(u)) ++spared_;
    else ++refused_;
  }
  pending_.clear();
}

bool LightMapCache::admit(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim) {
  choose();
  const Use u = useOf(mix, needed_u, brightness, dim);
  if (served(u)) return true;
  const std::size_t slot = slotFor(u);
  std::size_t& charged = isFine(slot) ? fine_bytes_ : chosen_bytes_;
  if (charged + slotBytes(slot) <= (isFine(slot) ? desc_.fine_budget : desc_.budget)) {
    needed_[slot] = 1;
    charged += slotBytes(slot);
    return true;
  }
  if (u.spare >= 0) {
    const std::size_t spare = spareSlot(u);
    if (!taken(spare) && chosen_bytes_ + slotBytes(spare) <= desc_.budget) {
      needed_[spare] = 1;
      chosen_bytes_ += slotBytes(spare);
    }
    if (taken(spare)) {
      ++spared_;
      return true;
    }
  }
  ++refused_;
  return false;
}

Status LightMapCache::build(StateCache& cache) {
  choose();
  const int steps = desc_.lattice_steps;
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; i + j <= steps; ++j)
      for (int k = 0; k < classes_; ++k)
        for (int t = 0; t < kTiers; ++t) {
      const LatticePoint p{i, j};
      const std::size_t index = slotOf(latticeIndex(p, steps), k, t);
      if (!needed_[index] || entry_of_[index] >= 0) continue;
      const int n = tierSize(t);
      Entry e;
      e.point = p;
      e.size = n;
      e.mix = latticeMix(p, steps);
      // The disc of radius U ends two texels inside the map's edge; widen U
      // so the extent its users need is still covered.
      e.u = extentOf(k) * n / (n - 4);
      e.format = desc_.format;
      const std::vector<float> g = generateLightMap(e.mix, e.u, n);
      const int side = quadrantSide(n);
      e.texture = genTexture();
      cache.bindNewTexture(0, e.texture.id());
      if (glLabelsOn())
        labelGlObject(GlObject::texture, e.texture.id(),
                      "light map " + std::to_string(n) + "x" + std::to_string(n) + " " + mapFormatName(e.format) + ", lattice (" +
                          std::to_string(p.i) + ", " + std::to_string(p.j) + "), extent " + std::to_string(e.u));
      setTextureSampling(GL_LINEAR, GL_CLAMP_TO_EDGE);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      if (e.format == MapFormat::f16) {
        std::vector<std::uint16_t> half(g.size());
        for (size_t k = 0; k < g.size(); ++k) half[k] = glm::packHalf1x16(g[k]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, side, side, 0, GL_LUMINANCE, GL_HALF_FLOAT_OES,
                     half.data());
        bytes_ += half.size() * 2;
      } else {
        std::vector<std::uint8_t> l8(g.size());
        for (size_t k = 0; k < g.size(); ++k)
          l8[k] = static_cast<std::uint8_t>(std::lround(std::clamp(g[k], 0.f, 1.f) * 255.f));
        glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, side, side, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, l8.data());
        bytes_ += l8.size();
      }
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      if (GLenum err = allocationError(GlAlloc::light_map); err != GL_NO_ERROR) {
        // Out of memory: every map again at half the size (a coarser
        // falloff, still within a few levels at 32), down to 16 texels.
        entries_.clear();
        std::fill(entry_of_.begin(), entry_of_.end(), -1);
        bytes_ = 0;
        chosen_bytes_ /= 4;  // the same slots at half the size
        fine_bytes_ /= 4;
        if (err != GL_OUT_OF_MEMORY || desc_.size <= kMinSize)
          return platformError(glErrorString(err) + " creating a " + std::to_string(n) + "x" +
                               std::to_string(n) + " light map");
        const int full = desc_.size;
        notes_.push_back("light maps: GL_OUT_OF_MEMORY at " + std::to_string(full) + "x" + std::to_string(full) +
                         "; made at " + std::to_string(full / 2) + "x" + std::to_string(full / 2) + " instead");
        desc_.size = full / 2;
        uses_.clear();  // their class ranges follow the size
        return build(cache);
      }
      entry_of_[index] = static_cast<int>(entries_.size());
      entries_.push_back(std::move(e));
    }
  return {};
}

const LightMapCache::Entry* LightMapCache::lookup(const Mix& mix, double needed_u, const glm::dvec3& brightness,
                                                  double dim) const {
  const int e = entryFor(useOf(mix, needed_u, brightness, dim));
  return e >= 0 ? &entries_[e] : nullptr;
}

}  // namespace lucent::render
