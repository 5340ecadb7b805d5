#include "gl/light_shapes.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/packing.hpp>

#include "platform/gl_alloc.hpp"
#include "platform/gl_label.hpp"

namespace lucent::render {

LightShapeCache::LightShapeCache(const Caps& caps, const GlExt& ext, const ShapeDesc& desc) : desc_(desc), ext_(ext) {
  if (desc_.cookie_size <= 0) desc_.cookie_size = ShapeDesc::kDefaultCookie;
  if (desc_.table_size <= 0) desc_.table_size = ShapeDesc::kDefaultTable;
  if (desc_.volume_size <= 0) desc_.volume_size = ShapeDesc::kDefaultVolume;
  desc_.table_size = std::min(desc_.table_size, caps.limits.max_texture_size);
  desc_.cookie_size = std::min(desc_.cookie_size, caps.limits.max_texture_size);
  const bool f16 = caps.hasExtension("GL_OES_texture_half_float") && caps.hasExtension("GL_OES_texture_half_float_linear");
  half_ = desc_.format != MapFormat::l8 && f16;
}

LightShapeCache::Shape* LightShapeCache::upload(std::map<Key, Shape>& into, const Key& key,
                                                const std::vector<float>& data, int w, int h, int d,
                                                StateCache& cache) {
  Shape shape;
  shape.texture = genTexture();
  const GLenum target = d > 0 ? GLenum(GL_TEXTURE_3D_OES) : GLenum(GL_TEXTURE_2D);
  if (d > 0)
    cache.bindNewTexture3D(0, shape.texture.id());
  else
    cache.bindNewTexture(0, shape.texture.id());
  if (glLabelsOn())
    labelGlObject(GlObject::texture, shape.texture.id(),
                  std::string(d > 0 ? "falloff volume " : h > 1 ? "spot cookie " : "radial table ") + std::to_string(w) + "x" +
                      std::to_string(h) + (d > 0 ? "x" + std::to_string(d) : ""));
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (d > 0) glTexParameteri(target, GL_TEXTURE_WRAP_R_OES, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  std::vector<std::uint16_t> half;
  std::vector<std::uint8_t> l8;
  const void* pixels = nullptr;
  GLenum type = GL_UNSIGNED_BYTE;
  const GLenum format = GL_LUMINANCE;
  if (half_) {
    half.resize(data.size());
    for (size_t i = 0; i < data.size(); ++i) half[i] = glm::packHalf1x16(data[i]);
    pixels = half.data(), type = GL_HALF_FLOAT_OES;
  } else {
    l8.resize(data.size());
    for (size_t i = 0; i < data.size(); ++i) l8[i] = std::uint8_t(std::lround(std::clamp(data[i], 0.f, 1.f) * 255.f));
    pixels = l8.data();
  }
  if (d > 0)
    ext_.texImage3D(target, 0, format, w, h, d, 0, format, type, pixels);
  else
    glTexImage2D(target, 0, format, w, h, 0, format, type, pixels);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (allocationError(GlAlloc::light_map) != GL_NO_ERROR) {
    failed_ = true;
    return nullptr;
  }
  shape.bytes = data.size() * (half_ ? 2 : 1);
  bytes_ += shape.bytes;
  return &into.emplace(key, std::move(shape)).first->second;
}

const LightShapeCache::Shape* LightShapeCache::cookie(const Light& light, StateCache& cache) {
  const Key key{light.exponent, light.cutoff_deg, 0, 0};
  if (auto it = cookies_.find(key); it != cookies_.end()) return &it->second;
  if (failed_) return nullptr;
  const int n = desc_.cookie_size;
  return upload(cookies_, key, generateCookie(light.exponent, light.cutoff_deg, n), quadrantSide(n), quadrantSide(n), 0,
                cache);
}

const LightShapeCache::Shape* LightShapeCache::radial(const glm::dvec3& k, double R, StateCache& cache) {
  const Key key{k.x, k.y, k.z, R};
  if (auto it = tables_.find(key); it != tables_.end()) return &it->second;
  if (failed_) return nullptr;
  const int n = desc_.table_size;
  Shape* s = upload(tables_, key, generateRadialTable(k, R, n), n, 1, 0, cache);
  if (s) s->scale = 1.0 / radialScale(k, R, n);
  return s;
}

const LightShapeCache::Shape* LightShapeCache::volume(const glm::dvec3& k, double R, StateCache& cache) {
  const Key key{k.x, k.y, k.z, R};
  if (auto it = volumes_.find(key); it != volumes_.end()) return &it->second;
  if (failed_ || !volumesAvailable()) return nullptr;
  const int n = desc_.volume_size;
  Shape* s = upload(volumes_, key, generateFalloffVolume(k, R, n), n, n, n, cache);
  if (s) s->scale = 1.0 / radialScale(k, R, n * n);
  return s;
}

}  // namespace lucent::render
