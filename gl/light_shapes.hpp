#pragma once
// The textures of the light models besides the 2D maps (their math is
// lighting/light_shapes_math.hpp): LightShapeCache makes spot cookies, radial
// falloff tables and falloff volumes (OES_texture_3D) on first use and
// keeps them.
#include <cstddef>
#include <map>
#include <tuple>
#include <vector>

#include <glm/glm.hpp>

#include "platform/caps.hpp"
#include "platform/gl_ext.hpp"
#include "gl/gl_object.hpp"
#include "gl/light_map.hpp"
#include "lighting/light_shapes_math.hpp"
#include "model/scene.hpp"
#include "gl/state_cache.hpp"

namespace lucent::render {

// Sizes chosen by measurement (bench's cookie_size, table_size and
// volume_size rows, docs/bench_light_models.csv): a 64 x 64 cookie, a
// 1024-texel radial table, a 16^3 volume; half-float where
// OES_texture_half_float_linear exists, else 8-bit.
struct ShapeDesc {
  int cookie_size = 0;  // 0: 64
  int table_size = 0;   // 0: 1024 (at most MAX_TEXTURE_SIZE)
  int volume_size = 0;  // 0: kDefaultVolume (16)
  MapFormat format = MapFormat::automatic;
  static constexpr int kDefaultCookie = kDefaultCookieSize, kDefaultTable = kDefaultTableSize,
                       kDefaultVolume = kDefaultVolumeSize;
};

class LightShapeCache {
 public:
  struct Shape {
    Texture texture;
    double scale = 1;  // radial and volume: 1 / A (see radialScale)
    std::size_t bytes = 0;
  };
  LightShapeCache(const Caps& caps, const GlExt& ext, const ShapeDesc& desc);
  bool volumesAvailable() const { return ext_.texImage3D != nullptr; }
  // Made on first use and kept; null when GL could not (out of memory).
  const Shape* cookie(const Light& light, StateCache& cache);
  const Shape* radial(const glm::dvec3& attenuation, double R, StateCache& cache);
  const Shape* volume(const glm::dvec3& attenuation, double R, StateCache& cache);
  std::size_t bytes() const { return bytes_; }
  int cookies() const { return int(cookies_.size()); }
  int tables() const { return int(tables_.size()); }
  int volumes() const { return int(volumes_.size()); }
  const ShapeDesc& desc() const { return desc_; }
  bool halfFloat() const { return half_; }
  bool failed() const { return failed_; }

 private:
  using Key = std::tuple<double, double, double, double>;
  Shape* upload(std::map<Key, Shape>& into, const Key& key, const std::vector<float>& data, int w, int h, int d,
                StateCache& cache);
  ShapeDesc desc_;
  GlExt ext_;
  bool half_ = false;
  bool failed_ = false;
  std::map<Key, Shape> cookies_, tables_, volumes_;
  std::size_t bytes_ = 0;
};

}  // namespace lucent::render
