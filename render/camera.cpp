#include "render/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace lucent::render {

CameraMatrices cameraMatrices(const Camera& camera, int width, int height) {
  CameraMatrices m;
  m.view = glm::lookAt(camera.position, camera.target, camera.up);
  m.proj = glm::perspective(glm::radians(camera.fov_y_deg),
                            static_cast<double>(width) / height, camera.near, camera.far);
  m.view_proj = m.proj * m.view;
  m.inv_view_proj = glm::inverse(m.view_proj);
  // The same view about the eye: no large terms to cancel in single floats.
  m.origin = camera.position;
  m.gpu_view_proj = m.proj * glm::lookAt(glm::dvec3(0), camera.target - camera.position, camera.up);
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
