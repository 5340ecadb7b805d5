// The emulated texgen (lightmap.vert.glsl with the CPU-folded 2x4 matrix)
// against OpenGL's object-linear definition: s = dot(plane_s, P),
// t = dot(plane_t, P), then (s, t, 0, 1) through the texture matrix.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/type_ptr.hpp>

#include "render/camera.hpp"
#include "render/evaluator.hpp"
#include "render/light_math.hpp"
#include "render/render_target.hpp"
#include "render/shader.hpp"
#include "render/texgen.hpp"
#include "support/gl_fixture.hpp"
#include "support/hand_draw.hpp"
#include "support/quadrant.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class TexgenGl : public GlTest {};

// lightmap.vert.glsl's uniforms: the world's view-projection and a texgen.
void setTexgenUniforms(GLuint program, const CameraMatrices& cm, const TexgenMatrix& tg) {
  const glm::mat4 vp(cm.view_proj);
  glUniformMatrix4fv(glGetUniformLocation(program, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniform4fv(glGetUniformLocation(program, "u_texgen_s"), 1, glm::value_ptr(glm::vec4(tg.row_s)));
  glUniform4fv(glGetUniformLocation(program, "u_texgen_t"), 1, glm::value_ptr(glm::vec4(tg.row_t)));
}

TEST_F(TexgenGl, MatchesObjectLinearDefinition) {
  const Scene scene = test::oneQuadScene({{-1.5, -0.8, -0.4}, {2.8, 0.6, 0.9}, {-0.5, 2.0, -0.7}}, {0.4, 0.8, 4.5},
                                         {0, 0.2, 0});
  const Surface& s = scene.surfaces[0];
  const int w = 160, h = 120;

  // Planes and a texture matrix that are not axis-aligned; chosen so (s, t)
  // stays in [0, 1] on the quad.
  const glm::dvec4 ps(0.11, 0.07, -0.05, 0.41), pt(-0.04, 0.12, 0.09, 0.52);
  glm::dmat4 tm(1.0);
  tm[0] = {0.9, 0.2, 0, 0};
  tm[1] = {-0.25, 0.85, 0, 0};
  tm[3] = {0.1, -0.05, 0, 1};
  const TexgenMatrix folded = foldTexgen(ps, pt, tm);

  auto target = RenderTarget::create(display(), w, h);
  ASSERT_TRUE(target.ok()) << target.error().message;
  auto prog = buildProgram({"lightmap.vert.glsl", "texgen_debug.frag.glsl", ""});
  ASSERT_TRUE(prog.ok()) << prog.error().message;
  const CameraMatrices cm = cameraMatrices(scene.camera, w, h);

  StateCache cache;
  cache.reset();
  const Buffer vb = test::bindQuadTriangles(cache, s.quad, glm::vec3(0, 0, 1), *target);
  cache.useProgram(prog->id());
  setTexgenUniforms(prog->id(), cm, folded);
  cache.drawArrays(GL_TRIANGLES, 0, 6);
  const Image img = target->readback(cache);
  test::unbindQuadTriangles();
  cache.reset();

  int compared = 0, worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto hit = intersectScene(scene, cm, pixelRay(cm, x, y, w, h));
      if (!hit || hit->ab.x < 0.02 || hit->ab.x > 0.98 || hit->ab.y < 0.02 || hit->ab.y > 0.98) continue;
      const glm::dvec4 P(hit->p, 1);
      const glm::dvec4 want = tm * glm::dvec4(glm::dot(ps, P), glm::dot(pt, P), 0, 1);
      ASSERT_GT(want.x, 0);
      ASSERT_LT(want.x, 1);
      for (int c = 0; c < 2; ++c)
        worst = std::max(worst, std::abs(int(img.at(x, y)[c]) - int(std::lround(want[c] * 255))));
      ++compared;
    }
  EXPECT_GT(compared, 2000);
  EXPECT_LE(worst, 1) << "texgen coordinates differ from the object-linear definition";
}

TEST_F(TexgenGl, AQuadrantMapFiltersAsTheWholeMap) {
  // A map is stored as its quadrant and read at (|s|, |t|) (render/light_math.hpp).
  // Through lightmap.vert/frag, a coarse 16-texel map over a floor that
  // reaches past its footprint on every side: the CPU's bilinear filtering
  // of the whole 16 x 16 image, with CLAMP_TO_EDGE, at the texgen's
  // coordinate, is what the GPU shows.
  const Scene scene = test::oneQuadScene({{-2, 0, 2}, {4, 0, 0}, {0, 0, -4}}, {0.3, 5, 0.2}, {0, 0, 0});
  const Surface& s = scene.surfaces[0];
  const int w = 160, h = 120, n = 16;
  const double U = 3.0;
  const SurfaceFrame f = surfaceFrame(s.quad);
  Light light;
  light.attenuation = {0.2, 0.3, 1};
  const LightOnSurface placed = placeLight(s, f, light, {0.35, 0.5, -0.2});
  ASSERT_TRUE(placed.lit);
  const TexgenMatrix tg = lightTexgen(f, placed, U);
  const std::vector<float> quadrant = generateLightMap(placed.mix, U, n);
  std::vector<std::uint8_t> l8(quadrant.size());
  for (std::size_t i = 0; i < quadrant.size(); ++i) l8[i] = std::uint8_t(std::lround(std::clamp(quadrant[i], 0.f, 1.f) * 255));
  std::vector<float> full = test::fullFromQuadrant(quadrant, n);
  for (float& v : full) v = float(std::lround(std::clamp(v, 0.f, 1.f) * 255)) / 255.f;

  auto target = RenderTarget::create(display(), w, h);
  ASSERT_TRUE(target.ok()) << target.error().message;
  auto prog = buildProgram({"lightmap.vert.glsl", "lightmap.frag.glsl", ""});
  ASSERT_TRUE(prog.ok()) << prog.error().message;
  const CameraMatrices cm = cameraMatrices(scene.camera, w, h);
  StateCache cache;
  cache.reset();
  const Texture tex = genTexture();
  cache.bindNewTexture(0, tex.id());
  setTextureSampling(GL_LINEAR, GL_CLAMP_TO_EDGE);  // as LightMapCache makes its maps
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const int side = quadrantSide(n);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, side, side, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, l8.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  const Buffer vb = test::bindQuadTriangles(cache, s.quad, glm::vec3(0, 1, 0), *target);
  cache.useProgram(prog->id());
  setTexgenUniforms(prog->id(), cm, tg);
  glUniform1i(glGetUniformLocation(prog->id(), "u_map"), 0);
  glUniform3f(glGetUniformLocation(prog->id(), "u_color"), 1, 1, 1);
  glUniform3f(glGetUniformLocation(prog->id(), "u_floor"), 0, 0, 0);
  cache.drawArrays(GL_TRIANGLES, 0, 6);
  const Image img = target->readback(cache);
  test::unbindQuadTriangles();
  cache.reset();

  // The whole map over texture coordinates ((s + 1) / 2, (t + 1) / 2).
  const auto sample = [&](double s_, double t_) { return test::sampleBilinear(full, n, (s_ + 1) / 2, (t_ + 1) / 2); };

  int compared = 0, lit = 0, outside = 0, worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto hit = intersectScene(scene, cm, pixelRay(cm, x, y, w, h));
      if (!hit || hit->ab.x < 0.02 || hit->ab.x > 0.98 || hit->ab.y < 0.02 || hit->ab.y > 0.98) continue;
      const glm::dvec2 st = tg.apply(hit->p);
      const double want = sample(st.x, st.y);
      worst = std::max(worst, std::abs(int(img.at(x, y)[0]) - int(std::lround(want * 255))));
      ++compared;
      lit += want > 0.05;
      outside += std::max(std::abs(st.x), std::abs(st.y)) > 1;
    }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(lit, 500);
  EXPECT_GT(outside, 200) << "the floor should reach past the map on some side";
  EXPECT_LE(worst, 1) << "the quadrant read at |s|, |t| differs from the whole map";
}

}  // namespace
