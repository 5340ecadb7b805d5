#pragma once
// The CPU evaluator: the lighting contract (docs/architecture.md) in double precision at
// chosen points, with no GL. The GPU `reference` is held to it.
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "model/camera.hpp"
#include "model/scene.hpp"

namespace lucent::render {

// One light's diffuse contribution c * S * max(0, n.l) / (kc + kl d + kq d^2)
// at p with unit normal n, the light being at `light_pos`.
glm::dvec3 lightContribution(const Light& light, const glm::dvec3& light_pos,
                             const glm::dvec3& p, const glm::dvec3& n);

// E(p): ambient plus every light, at the positions given (one per light).
glm::dvec3 irradiance(const Scene& scene, const std::vector<glm::dvec3>& light_positions,
                      const glm::dvec3& p, const glm::dvec3& n);

// Bilinear sampling as GL_LINEAR does it, with the wraps given; t = 0 is
// the image's top row.
glm::dvec3 sampleTexture(const Image& image, glm::dvec2 uv, Wrap wrap_s = Wrap::repeat,
                         Wrap wrap_t = Wrap::repeat);

// a(p) = base_color * texture(uv), in [0, 1].
glm::dvec3 albedo(const Material& material, glm::dvec2 uv);

struct Hit {
  int surface = -1;
  double t = 0;  // distance along the ray
  glm::dvec3 p{0};
  glm::dvec3 n{0};
  glm::dvec2 uv{0};   // texture coordinates (uv_scale applied)
  glm::dvec2 ab{0};   // parallelogram coordinates in [0, 1]
};

std::optional<Hit> intersectSurface(const Scene& scene, int surface, const Ray& ray);
// Nearest surface along the ray within the camera's near..far range.
std::optional<Hit> intersectScene(const Scene& scene, const CameraMatrices& m, const Ray& ray);

// out(p) = clamp(a * E, 0, 1) per channel.
glm::dvec3 shade(const Scene& scene, const std::vector<glm::dvec3>& light_positions,
                 const Hit& hit);

// The 8-bit level a framebuffer stores for v in [0, 1].
int toLevel(double v);

std::vector<glm::dvec3> lightPositionsAt(const Scene& scene, int frame);

}  // namespace lucent::render
