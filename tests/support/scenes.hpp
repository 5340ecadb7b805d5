#pragma once
// Scenes built in code for GL tests.
#include "render/renderer.hpp"
#include "model/scene.hpp"

namespace lucent::test {

inline render::RendererDesc sized(int w, int h) {
  render::RendererDesc d;
  d.width = w;
  d.height = h;
  return d;
}

// Costs under which auto draws curved pieces from tables (or volumes):
// theirs priced at nothing, so per pixel never costs less (docs/planner.md,
// "Curved pieces"). For the tests of tables under auto: on llvmpipe's own
// profile auto draws those pieces per pixel.
inline render::CostProfile freeTables() {
  render::CostProfile c;
  c.radial_fragment_ns = c.radial_light_ns = 0;
  return c;
}
inline render::RendererDesc sizedFreeTables(int w, int h) {
  render::RendererDesc d = sized(w, h);
  d.costs = freeTables();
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

// A side x side floor at y = 0 centred on the origin, of one grey base
// colour, with no lights and the default camera.
inline render::Scene greyFloor(double side, double grey) {
  render::Scene s;
  render::Material m;
  m.base_color = {grey, grey, grey};
  s.materials.push_back(m);
  render::Surface floor;
  floor.quad = {{-side / 2, 0, side / 2}, {side, 0, 0}, {0, 0, -side}};
  s.surfaces.push_back(floor);
  return s;
}

}  // namespace lucent::test

namespace lucent::test {

// A 40 x 40 floor seen from above with n dim inverse-square point lights
// scattered over it (fixed seed), low enough that each lights a small disc.
inline render::Scene manyLightFloor(int n, double color = 0.02) {
  render::Scene s;
  s.camera.position = {0, 24, 22};
  s.camera.target = {0, 0, -1};
  s.ambient = {0.05, 0.05, 0.05};
  s.materials.push_back(render::Material{});
  render::Surface floor;
  floor.quad = {{-20, 0, 20}, {40, 0, 0}, {0, 0, -40}};
  s.surfaces.push_back(floor);
  unsigned state = 12345;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24);
  };
  for (int i = 0; i < n; ++i) {
    render::Light l;
    l.position = {-19 + 38 * next(), 0.2 + 0.6 * next(), -19 + 38 * next()};
    l.color = glm::dvec3(color * (0.5 + next()), color * (0.5 + next()), color * (0.5 + next()));
    l.attenuation = {0, 0, 1};
    s.lights.push_back(l);
  }
  return s;
}

// A 10 x 10 floor (base colour 0.8) under 20 dim lights and one bright one
// 3 over its centre: c (h / d) / att(d) at the far corners (d 7.68) is
// 0.39 c, so c = 50 takes 0.8 x E past 15 everywhere.
inline render::Scene saturatedFloor(double bright) {
  render::Scene s;
  s.camera.position = {0, 8, 9};
  s.camera.target = {0, 0, 0};
  s.materials.push_back(render::Material{});
  s.materials[0].base_color = glm::dvec3(0.8);
  render::Surface floor;
  floor.quad = {{-5, 0, 5}, {10, 0, 0}, {0, 0, -10}};
  s.surfaces.push_back(floor);
  render::Light top;
  top.position = {0, 3, 0};
  top.color = glm::dvec3(bright);
  top.attenuation = {1, 0, 0};
  s.lights.push_back(top);
  for (int i = 0; i < 20; ++i) {
    render::Light l;
    l.position = {-4.5 + 0.45 * i, 0.3 + 0.03 * i, 4 - 0.4 * i};
    l.color = glm::dvec3(0.3);
    l.attenuation = {0, 0, 1};
    s.lights.push_back(l);
  }
  return s;
}

// saturatedFloor's floor under two bright lights, one over each half
// (inverse-square, `bright` each, at 1 over x = -3 and x = 3), and the same
// 20 faint ones. Each light takes its own half far past 1 (0.8 x bright /
// 205 at least), neither the other's (0.8 x bright / 855 at its far
// corners): the floor saturates in parts, not whole.
inline render::Scene saturatedHalves(double bright) {
  render::Scene s = saturatedFloor(bright);
  s.lights[0].position = {-3, 1, 0};
  s.lights[0].attenuation = {0, 0, 1};
  render::Light right = s.lights[0];
  right.position = {3, 1, 0};
  s.lights.insert(s.lights.begin() + 1, right);
  return s;
}

}  // namespace lucent::test
