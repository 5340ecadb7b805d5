#include "model/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace lucent::render {

CameraMatrices cameraMatrices(const Camera& camera, int width, int height) {
  CameraMatrices m;
  m.view = glm::lookAt(camera.position, camera.target, camera.up);
  m.proj = glm::perspective(glm::radians(camera.fov_y_deg),
                            static_cast<double>(width) / height, camera.near, camera.far);
  m.view_proj = m.proj * m.view;
  m.inv_view_proj = glm::inverse(m.view_proj);
  // The eye rounded to a multiple of kGpuOriginGrid: near the world's
  // origin nothing moves (a floor at y = 0 stays an exact 0, which the
  // shaders' perspective-correct interpolation keeps exact, and a light in
  // its plane stays unlit), and far from it the origin is within half the
  // grid of the eye. The same view about it: no large terms to cancel in
  // single floats.
  m.origin = glm::round(camera.position / kGpuOriginGrid) * kGpuOriginGrid;
  m.gpu_view_proj = m.proj * glm::lookAt(camera.position - m.origin, camera.target - m.origin, camera.up);
  return m;
}

glm::dvec2 pixelCenterNdc(int x, int y, int width, int height) {
  return {(x + 0.5) / width * 2.0 - 1.0, 1.0 - (y + 0.5) / height * 2.0};
}

Ray pixelRay(const CameraMatrices& m, int x, int y, int width, int height) {
  const glm::dvec2 ndc = pixelCenterNdc(x, y, width, height);
  glm::dvec4 nearP = m.inv_view_proj * glm::dvec4(ndc, -1.0, 1.0);
  glm::dvec4 farP = m.inv_view_proj * glm::dvec4(ndc, 1.0, 1.0);
  const glm::dvec3 a = glm::dvec3(nearP) / nearP.w;
  const glm::dvec3 b = glm::dvec3(farP) / farP.w;
  return {a, glm::normalize(b - a)};
}

}  // namespace lucent::render
