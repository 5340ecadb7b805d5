#pragma once
// Scenes built in code for GL tests.
#include "render/renderer.hpp"
#include "render/scene.hpp"

namespace lucent::test {

inline render::RendererDesc sized(int w, int h) {
  render::RendererDesc d;
  d.width = w;
  d.height = h;
  return d;
}

// A camera at z = 1 looking down -z with a 90 degree field of view over a
// quad at z = 0 that covers the whole view (and more).
inline render::Scene fullScreenQuad(glm::dvec3 base_color) {
  render::Scene s;
  s.camera.position = {0, 0, 1};
  s.camera.target = {0, 0, 0};
  s.camera.fov_y_deg = 90;
  render::Material white;
  s.materials.push_back(white);
  render::Material m;
  m.base_color = base_color;
  s.materials.push_back(m);
  render::Surface q;
  q.quad = {{-4, -4, 0}, {8, 0, 0}, {0, 8, 0}};
  q.material = 1;
  s.surfaces.push_back(q);
  return s;
}

}  // namespace lucent::test
