// The emulated texgen (lightmap.vert.glsl with the CPU-folded 2x4 matrix)
// against OpenGL's object-linear definition: s = dot(plane_s, P),
// t = dot(plane_t, P), then (s, t, 0, 1) through the texture matrix.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/type_ptr.hpp>

#include "model/camera.hpp"
#include "lighting/evaluator.hpp"
#include "lighting/light_math.hpp"
#include "gl/render_target.hpp"
#include "gl/shader.hpp"
#include "lighting/texgen.hpp"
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
  // A map is stored as its quadrant and read at (|s|, |t|) (lighting/light_math.hpp).
  // Through lightmap.vert/frag, a coarse 16-texel map over a floor that
  // reaches past its footprint on every side, drawn on this device from the
  // quadrant at the texgen's (s, t), and from the whole 16 x 16 image at
  // ((1 + s) / 2, (1 + t) / 2), both GL_LINEAR with CLAMP_TO_EDGE. The two
  // must agree. Each driver filters with its own weight precision (aarch64's
  // llvmpipe is 2 levels from a double-precision bilinear filter here), so
  // the device's own read of the whole map is the reference. The shader
  // takes abs() of its coordinates, so they must not be negative: the whole
  // image, symmetric about the light, is drawn four times, at
  // ((1 +- s) / 2, (1 +- t) / 2), and each pixel compared with the draw
  // whose signs are those of its (s, t).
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
  const auto toL8 = [](const std::vector<float>& v) {
    std::vector<std::uint8_t> l8(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) l8[i] = std::uint8_t(std::lround(std::clamp(v[i], 0.f, 1.f) * 255));
    return l8;
  };
  const std::vector<float> full = test::fullFromQuadrant(quadrant, n);

  auto target = RenderTarget::create(display(), w, h);
  ASSERT_TRUE(target.ok()) << target.error().message;
  auto prog = buildProgram({"lightmap.vert.glsl", "lightmap.frag.glsl", ""});
  ASSERT_TRUE(prog.ok()) << prog.error().message;
  const CameraMatrices cm = cameraMatrices(scene.camera, w, h);
  StateCache cache;
  cache.reset();
  const auto draw = [&](const std::vector<std::uint8_t>& texels, int side, const TexgenMatrix& texgen) {
    const Texture tex = genTexture();
    cache.bindNewTexture(0, tex.id());
    setTextureSampling(GL_LINEAR, GL_CLAMP_TO_EDGE);  // as LightMapCache makes its maps
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, side, side, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, texels.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    const Buffer vb = test::bindQuadTriangles(cache, s.quad, glm::vec3(0, 1, 0), *target);
    cache.useProgram(prog->id());
    setTexgenUniforms(prog->id(), cm, texgen);
    glUniform1i(glGetUniformLocation(prog->id(), "u_map"), 0);
    glUniform3f(glGetUniformLocation(prog->id(), "u_color"), 1, 1, 1);
    glUniform3f(glGetUniformLocation(prog->id(), "u_floor"), 0, 0, 0);
    cache.drawArrays(GL_TRIANGLES, 0, 6);
    Image img = target->readback(cache);
    test::unbindQuadTriangles();
    cache.reset();
    return img;
  };
  const Image from_quadrant = draw(toL8(quadrant), quadrantSide(n), tg);
  std::vector<Image> from_whole;  // signs of (s, t): (+, +), (-, +), (+, -), (-, -)
  for (const double sign_t : {1.0, -1.0})
    for (const double sign_s : {1.0, -1.0}) {
      TexgenMatrix whole;
      whole.row_s = tg.row_s * (0.5 * sign_s) + glm::dvec4(0, 0, 0, 0.5);
      whole.row_t = tg.row_t * (0.5 * sign_t) + glm::dvec4(0, 0, 0, 0.5);
      from_whole.push_back(draw(toL8(full), n, whole));
    }

  int compared = 0, lit = 0, outside = 0, worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto hit = intersectScene(scene, cm, pixelRay(cm, x, y, w, h));
      if (!hit || hit->ab.x < 0.02 || hit->ab.x > 0.98 || hit->ab.y < 0.02 || hit->ab.y > 0.98) continue;
      const glm::dvec2 st = tg.apply(hit->p);
      const Image& whole = from_whole[(st.x < 0 ? 1 : 0) + (st.y < 0 ? 2 : 0)];
      worst = std::max(worst, std::abs(int(from_quadrant.at(x, y)[0]) - int(whole.at(x, y)[0])));
      ++compared;
      lit += test::sampleBilinear(full, n, (st.x + 1) / 2, (st.y + 1) / 2) > 0.05;
      outside += std::max(std::abs(st.x), std::abs(st.y)) > 1;
    }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(lit, 500);
  EXPECT_GT(outside, 200) << "the floor should reach past the map on some side";
  std::printf("quadrant against the whole map: max %d levels over %d pixels (%d lit, %d past the map)\n", worst,
              compared, lit, outside);
  EXPECT_LE(worst, 1) << "the quadrant read at |s|, |t| differs from the whole map";
}

}  // namespace
