#pragma once
// Camera and pixel conventions of DESIGN section 9, pure math over GLM.
#include <glm/glm.hpp>

#include "render/scene.hpp"

namespace lucent::render {

struct CameraMatrices {
  glm::dmat4 view{1.0};
  glm::dmat4 proj{1.0};
  glm::dmat4 view_proj{1.0};
  glm::dmat4 inv_view_proj{1.0};
};

CameraMatrices cameraMatrices(const Camera& camera, int width, int height);

struct Ray {
  glm::dvec3 origin{0};
  glm::dvec3 dir{0, 0, -1};  // unit
};

// NDC of the centre of pixel (x, y), y counted from the top.
glm::dvec2 pixelCenterNdc(int x, int y, int width, int height);

// The view ray through the centre of pixel (x, y), starting on the near plane.
Ray pixelRay(const CameraMatrices& m, int x, int y, int width, int height);

}  // namespace lucent::render
