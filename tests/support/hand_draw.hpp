#pragma once
// For GL tests that draw one shader by hand over a quad: its two triangles
// (position, normal, uv: 8 floats a vertex) in a buffer, the shader
// attributes pointed at them, and the target cleared to blue.
#include <vector>

#include "gl/gl_object.hpp"
#include "gl/render_target.hpp"
#include "model/scene.hpp"
#include "gl/shader.hpp"
#include "gl/state_cache.hpp"

namespace lucent::test {

inline render::Buffer bindQuadTriangles(render::StateCache& cache, const render::Quad& q, const glm::vec3& normal,
                                        render::RenderTarget& target) {
  std::vector<float> v;
  for (glm::dvec2 ab : {glm::dvec2(0, 0), {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}) {
    const glm::vec3 p(q.origin + ab.x * q.u + ab.y * q.v);
    v.insert(v.end(), {p.x, p.y, p.z, normal.x, normal.y, normal.z, 0, 0});
  }
  render::Buffer vb = render::genBuffer();
  cache.bindArrayBuffer(vb.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  for (GLuint a : {render::kAttribPosition, render::kAttribNormal, render::kAttribUv}) glEnableVertexAttribArray(a);
  glVertexAttribPointer(render::kAttribPosition, 3, GL_FLOAT, GL_FALSE, 32, nullptr);
  glVertexAttribPointer(render::kAttribNormal, 3, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(12));
  glVertexAttribPointer(render::kAttribUv, 2, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(24));
  cache.bindFramebuffer(target.framebuffer());
  cache.viewport(0, 0, target.width(), target.height());
  glClearColor(0, 0, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  return vb;
}

// A scene of one quad under the default material, seen from eye towards target.
inline render::Scene oneQuadScene(const render::Quad& q, const glm::dvec3& eye, const glm::dvec3& target) {
  render::Scene scene;
  scene.materials.emplace_back();
  render::Surface s;
  s.quad = q;
  scene.surfaces.push_back(s);
  scene.camera.position = eye;
  scene.camera.target = target;
  return scene;
}

inline void unbindQuadTriangles() {
  for (GLuint a : {render::kAttribPosition, render::kAttribNormal, render::kAttribUv}) glDisableVertexAttribArray(a);
}

}  // namespace lucent::test
