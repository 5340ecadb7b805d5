#include "render/evaluator.hpp"

#include <algorithm>
#include <cmath>

namespace lucent::render {

glm::dvec3 lightContribution(const Light& light, const glm::dvec3& light_pos,
                             const glm::dvec3& p, const glm::dvec3& n) {
  const glm::dvec3 toLight = light_pos - p;
  const double d = glm::length(toLight);
  if (d <= 0) return glm::dvec3(0);
  const glm::dvec3 l = toLight / d;
  const double ndotl = std::max(0.0, glm::dot(n, l));
  if (ndotl <= 0) return glm::dvec3(0);  // one-sided: behind the plane
  double spot = 1;
  if (light.type == LightType::spot) {
    const double c = glm::dot(-l, light.direction);
    const double cosCut = std::cos(glm::radians(light.cutoff_deg));
    spot = c >= cosCut ? (light.exponent == 0 ? 1.0 : std::pow(std::max(c, 0.0), light.exponent))
                       : 0.0;
  }
  const glm::dvec3 k = light.attenuation;
  return light.color * (spot * ndotl / (k.x + k.y * d + k.z * d * d));
}

glm::dvec3 irradiance(const Scene& scene, const std::vector<glm::dvec3>& light_positions,
                      const glm::dvec3& p, const glm::dvec3& n) {
  glm::dvec3 e = scene.ambient;
  for (size_t i = 0; i < scene.lights.size(); ++i)
    e += lightContribution(scene.lights[i], light_positions[i], p, n);
  return e;
}

glm::dvec3 sampleTexture(const Image& image, glm::dvec2 uv) {
  const double x = uv.x * image.width - 0.5;
  const double y = uv.y * image.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int x0 = wrap(static_cast<long long>(fx), image.width);
  const int x1 = wrap(static_cast<long long>(fx) + 1, image.width);
  const int y0 = wrap(static_cast<long long>(fy), image.height);
  const int y1 = wrap(static_cast<long long>(fy) + 1, image.height);
  glm::dvec3 out;
  for (int c = 0; c < 3; ++c) {
    const double top = image.at(x0, y0)[c] * (1 - tx) + image.at(x1, y0)[c] * tx;
    const double bottom = image.at(x0, y1)[c] * (1 - tx) + image.at(x1, y1)[c] * tx;
    out[c] = (top * (1 - ty) + bottom * ty) / 255.0;
  }
  return out;
}

glm::dvec3 albedo(const Material& material, glm::dvec2 uv) {
  if (!material.texture) return material.base_color;
  return material.base_color * sampleTexture(*material.texture, uv);
}

std::optional<Hit> intersectSurface(const Scene& scene, int index, const Ray& ray) {
  const Surface& s = scene.surfaces[index];
  const Quad& q = s.quad;
  const glm::dvec3 nraw = glm::cross(q.u, q.v);
  const double denom = glm::dot(ray.dir, nraw);
  if (std::abs(denom) < 1e-300) return std::nullopt;
  const double t = glm::dot(q.origin - ray.origin, nraw) / denom;
  const glm::dvec3 p = ray.origin + t * ray.dir;
  // Solve p - origin = a*u + b*v in the plane via the cross-product identity.
  const glm::dvec3 w = p - q.origin;
  const double nn = glm::dot(nraw, nraw);
  const double a = glm::dot(glm::cross(w, q.v), nraw) / nn;
  const double b = glm::dot(glm::cross(q.u, w), nraw) / nn;
  if (a < 0 || a > 1 || b < 0 || b > 1) return std::nullopt;
  Hit h;
  h.surface = index;
  h.t = t;
  h.p = p;
  h.n = nraw / std::sqrt(nn);
  h.ab = {a, b};
  h.uv = glm::dvec2(a, b) * s.uv_scale;
  return h;
}

std::optional<Hit> intersectScene(const Scene& scene, const CameraMatrices& m, const Ray& ray) {
  std::optional<Hit> best;
  const glm::dvec3 forward = -glm::dvec3(glm::transpose(m.view)[2]);
  for (int i = 0; i < static_cast<int>(scene.surfaces.size()); ++i) {
    auto h = intersectSurface(scene, i, ray);
    if (!h || h->t < 0) continue;
    // Clip against the far plane by view depth (the ray starts at near).
    const double depth = glm::dot(h->p - scene.camera.position, forward);
    if (depth > scene.camera.far) continue;
    if (!best || h->t < best->t) best = h;
  }
  return best;
}

glm::dvec3 shade(const Scene& scene, const std::vector<glm::dvec3>& light_positions,
                 const Hit& hit) {
  const Material& mat = scene.materials[scene.surfaces[hit.surface].material];
  const glm::dvec3 e = irradiance(scene, light_positions, hit.p, hit.n);
  return glm::clamp(albedo(mat, hit.uv) * e, 0.0, 1.0);
}

int toLevel(double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

std::vector<glm::dvec3> lightPositionsAt(const Scene& scene, int frame) {
  std::vector<glm::dvec3> out;
  out.reserve(scene.lights.size());
  for (const Light& l : scene.lights) out.push_back(lightPositionAt(l, frame));
  return out;
}

}  // namespace lucent::render
