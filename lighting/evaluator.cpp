#include "lighting/evaluator.hpp"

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
  return light.color * (spot * ndotl / attenuationAt(k, d));
}

glm::dvec3 irradiance(const Scene& scene, const std::vector<glm::dvec3>& light_positions,
                      const glm::dvec3& p, const glm::dvec3& n) {
  glm::dvec3 e = scene.ambient;
  for (size_t i = 0; i < scene.lights.size(); ++i)
    e += lightContribution(scene.lights[i], light_positions[i], p, n);
  return e;
}

glm::dvec3 sampleTexture(const Image& image, glm::dvec2 uv, Wrap wrap_s, Wrap wrap_t) {
  // GL_LINEAR: the wrap applies to the texel indices (ES 2.0 section 3.7.7).
  const double x = uv.x * image.width - 0.5;
  const double y = uv.y * image.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto index = [](long long i, int n, Wrap w) {
    if (w == Wrap::repeat) return static_cast<int>(((i % n) + n) % n);
    if (w == Wrap::mirror) {
      const long long m = ((i % (2LL * n)) + 2LL * n) % (2LL * n);
      return static_cast<int>(m < n ? m : 2LL * n - 1 - m);
    }
    return static_cast<int>(std::clamp<long long>(i, 0, n - 1));
  };
  const int x0 = index(static_cast<long long>(fx), image.width, wrap_s);
  const int x1 = index(static_cast<long long>(fx) + 1, image.width, wrap_s);
  const int y0 = index(static_cast<long long>(fy), image.height, wrap_t);
  const int y1 = index(static_cast<long long>(fy) + 1, image.height, wrap_t);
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
  return material.base_color * sampleTexture(*material.texture, uv, material.wrap_s, material.wrap_t);
}

namespace {

// Nearest triangle of a mesh piece along the ray (Moller-Trumbore), with its
// normal and uv interpolated as the rasterizer does (then normalized).
bool rayMeetsBox(const Ray& ray, const glm::dvec3& inv_dir, const MeshBvhNode& n, double t_max) {
  double t0 = 0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    double n0 = (n.lo[a] - ray.origin[a]) * inv_dir[a], n1 = (n.hi[a] - ray.origin[a]) * inv_dir[a];
    if (n0 > n1) std::swap(n0, n1);
    // NaN (a zero direction component on the box's face) keeps the bounds.
    t0 = n0 > t0 ? n0 : t0;
    t1 = n1 < t1 ? n1 : t1;
    if (t0 > t1 * (1 + 1e-12) + 1e-12) return false;
  }
  return true;
}

std::optional<Hit> intersectMesh(const Surface& s, int index, const Ray& ray) {
  std::optional<Hit> best;
  const std::vector<MeshVertex>& v = s.mesh->vertices;
  auto triangle = [&](size_t i) {
    const glm::dvec3 p0(v[i].position), p1(v[i + 1].position), p2(v[i + 2].position);
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
    const glm::dvec3 pv = glm::cross(ray.dir, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-300) return;
    const double inv = 1.0 / det;
    const glm::dvec3 tv = ray.origin - p0;
    const double b1 = glm::dot(tv, pv) * inv;
    if (b1 < 0 || b1 > 1) return;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double b2 = glm::dot(ray.dir, qv) * inv;
    if (b2 < 0 || b1 + b2 > 1) return;
    const double t = glm::dot(e2, qv) * inv;
    if (t < 0 || (best && t >= best->t)) return;
    const double b0 = 1 - b1 - b2;
    Hit h;
    h.surface = index;
    h.t = t;
    h.p = ray.origin + t * ray.dir;
    const glm::dvec3 n = b0 * glm::dvec3(v[i].normal) + b1 * glm::dvec3(v[i + 1].normal) + b2 * glm::dvec3(v[i + 2].normal);
    h.n = glm::length(n) > 0 ? glm::normalize(n) : glm::normalize(glm::cross(e1, e2));
    h.uv = b0 * glm::dvec2(v[i].uv) + b1 * glm::dvec2(v[i + 1].uv) + b2 * glm::dvec2(v[i + 2].uv);
    h.ab = paramsOf(s.quad, quadParams(s.quad), h.p);
    best = h;
  };
  const Mesh& m = *s.mesh;
  if (m.bvh.empty()) {
    for (size_t i = 0; i + 2 < v.size(); i += 3) triangle(i);
    return best;
  }
  const glm::dvec3 inv_dir = 1.0 / ray.dir;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const MeshBvhNode& n = m.bvh[size_t(stack[--top])];
    if (!rayMeetsBox(ray, inv_dir, n, best ? best->t : 1e300)) continue;
    if (n.count > 0) {
      for (int k = n.first; k < n.first + n.count; ++k) triangle(size_t(3 * m.bvh_triangles[size_t(k)]));
    } else if (top + 2 <= 128) {
      stack[top++] = n.right;
      stack[top++] = int(&n - m.bvh.data()) + 1;
    }
  }
  return best;
}

}  // namespace

std::optional<Hit> intersectSurface(const Scene& scene, int index, const Ray& ray) {
  const Surface& s = scene.surfaces[index];
  if (s.mesh) return intersectMesh(s, index, ray);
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
