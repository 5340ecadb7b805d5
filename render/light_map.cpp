#include "render/light_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/packing.hpp>

#include "platform/gl_alloc.hpp"
#include "render/image.hpp"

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
  const int points = (d.lattice_steps + 1) * (d.lattice_steps + 2) / 2;
  c.needed_.assign(points, 0.0);
  c.entry_of_.assign(points, -1);
  return c;
}

void LightMapCache::require(const Mix& mix, double needed_u) {
  const LatticePoint p = nearestLatticePoint(mix, desc_.lattice_steps);
  const int i = latticeIndex(p, desc_.lattice_steps);
  // The map is read at a u (see latticeFit): its extent covers a needed_u.
  const double a = latticeFit(mix, latticeMix(p, desc_.lattice_steps), needed_u);
  needed_[i] = std::max(needed_[i], std::clamp(a * needed_u, 0.25, desc_.max_u));
}

Status LightMapCache::build(StateCache& cache) {
  const int steps = desc_.lattice_steps;
  const int n = desc_.size;
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; i + j <= steps; ++j) {
      const LatticePoint p{i, j};
      const int index = latticeIndex(p, steps);
      if (needed_[index] <= 0 || entry_of_[index] >= 0) continue;
      Entry e;
      e.point = p;
      e.mix = latticeMix(p, steps);
      // The disc of radius U ends two texels inside the map's edge; widen U
      // so the extent its users need is still covered.
      e.u = needed_[index] * n / (n - 4);
      e.format = desc_.format;
      const std::vector<float> g = generateLightMap(e.mix, e.u, n);
      e.texture = genTexture();
      cache.bindNewTexture(0, e.texture.id());
      setTextureSampling(GL_LINEAR, GL_CLAMP_TO_EDGE);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      if (e.format == MapFormat::f16) {
        std::vector<std::uint16_t> half(g.size());
        for (size_t k = 0; k < g.size(); ++k) half[k] = glm::packHalf1x16(g[k]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, n, n, 0, GL_LUMINANCE, GL_HALF_FLOAT_OES,
                     half.data());
        bytes_ += half.size() * 2;
      } else {
        std::vector<std::uint8_t> l8(g.size());
        for (size_t k = 0; k < g.size(); ++k)
          l8[k] = static_cast<std::uint8_t>(std::lround(std::clamp(g[k], 0.f, 1.f) * 255.f));
        glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, n, n, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, l8.data());
        bytes_ += l8.size();
      }
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      if (GLenum err = allocationError(GlAlloc::light_map); err != GL_NO_ERROR) {
        // Out of memory: every map again at half the size (a coarser
        // falloff, still within a few levels at 32), down to 16 texels.
        entries_.clear();
        std::fill(entry_of_.begin(), entry_of_.end(), -1);
        bytes_ = 0;
        if (err != GL_OUT_OF_MEMORY || desc_.size <= kMinSize)
          return platformError(glErrorString(err) + " creating a " + std::to_string(n) + "x" +
                               std::to_string(n) + " light map");
        notes_.push_back("light maps: GL_OUT_OF_MEMORY at " + std::to_string(n) + "x" + std::to_string(n) +
                         "; made at " + std::to_string(n / 2) + "x" + std::to_string(n / 2) + " instead");
        desc_.size = n / 2;
        return build(cache);
      }
      entry_of_[index] = static_cast<int>(entries_.size());
      entries_.push_back(std::move(e));
    }
  return {};
}

const LightMapCache::Entry* LightMapCache::lookup(const Mix& mix) const {
  const int i = latticeIndex(nearestLatticePoint(mix, desc_.lattice_steps), desc_.lattice_steps);
  return entry_of_[i] >= 0 ? &entries_[entry_of_[i]] : nullptr;
}

}  // namespace lucent::render
