// The light models of docs/architecture.md, "Other light models", on the GPU:
// projective spots (cookies
// read at the projected coordinate), radial falloff tables and falloff volumes, each
// against the reference at 800x480 on tests/scenes' spot and mesh scenes; projective
// texgen against its definition; spots behind or missing; the fallback to
// radial without OES_texture_3D.
#include <algorithm>
#include <cmath>

#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include "model/camera.hpp"
#include "lighting/evaluator.hpp"
#include "gl/light_shapes.hpp"
#include "gl/render_target.hpp"
#include "gl/shader.hpp"
#include "support/hand_draw.hpp"
#include "support/method_compare.hpp"
#include "support/run_command.hpp"
#include "support/quadrant.hpp"
#include "support/scoped_env.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

class LightModels : public test::MethodTest {
 protected:
  // Half-float textures (maps, cookies, tables, volumes). Without them (the
  // GLES2-minimum rerun) 8-bit maps and tables send bright lights per pixel
  // and 2D maps are 256 x 256 l8 (16 KiB each as quadrants): the pass kinds and the
  // memory goal are this driver's, the accuracy bounds hold on both.
  static bool halfFloat() { return display().caps().hasExtension("GL_OES_texture_half_float_linear"); }
  // Every pass of the last plan: none per pixel, and how many hold spots.
  static void expectNoReferencePasses(const Plan& plan, const char* what) {
    for (const PlannedPass& p : plan.passes) EXPECT_NE(p.kind, PassKind::pixel) << what;
  }
};

constexpr std::size_t kMemoryGoal = 128 * 1024;

TEST_F(LightModels, ProjectiveSpotsOnAFloorAndAWall) {
  const Scene s = load("tests/scenes/spot_floor_wall.json");
  for (Method m : {Method::multi, Method::automatic}) {
    const test::MethodRun r = run(s, m);
    test::printRun(methodName(m), r);
    // auto merges these moving spots at the built-in costs (below), and an
    // 8-bit merge filters coarser on aarch64: measured 4 there, 2 on x86.
    EXPECT_LE(r.err.p999, 3 + (m == Method::automatic ? test::kCrossArchMergeLevels : 0)) << methodName(m);
    EXPECT_LE(r.err.max, 8) << methodName(m);  // the spots' bound, at the cone's edge
    if (halfFloat()) {
      EXPECT_LT(r.light_map_bytes, kMemoryGoal) << methodName(m);
    }
  }
  if (!halfFloat()) return;
  // Both spots are drawn from light maps and cookies, none per pixel; the
  // floor's spot misses the wall (its cone meets the floor first). (At the
  // built-in costs auto merges these soft spots on frame 0, a merge it
  // would redo while they move: priced high here, it draws their passes.)
  RendererDesc desc = test::sized(800, 480);
  desc.costs.merge_texel_ns = 1e9;
  auto r = Renderer::create(display(), s, desc);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  const Plan& plan = *(*r)->lastPlan();
  expectNoReferencePasses(plan, "spot_floor_wall");
  int spots = 0;
  for (const PlannedPass& p : plan.passes) spots += p.spots;
  EXPECT_EQ(spots, 3);
  EXPECT_EQ((*r)->lightShapes()->cookies(), 2);  // one per (exponent, cutoff)
}

TEST_F(LightModels, CurvedMeshesUnderThreePointLights) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;

  for (const char* file : {"tests/scenes/duck_points.json", "tests/scenes/bunny_points.json"}) {
    const Scene s = load(file);
    for (Method m : {Method::radial, Method::volume}) {
      for (bool per_vertex : {false, true}) {
        RendererDesc d = test::sized(800, 480);
        d.lambert_per_vertex = per_vertex;
        const test::MethodRun r = run(s, m, d);
        char what[160];
        std::snprintf(what, sizeof what, "%s %s, Lambert per %s", file, methodName(m), per_vertex ? "vertex" : "fragment");
        test::printRun(what, r);
        EXPECT_LT(r.light_map_bytes, kMemoryGoal) << what;  // tables and volumes only
        if (!per_vertex) {
          EXPECT_LE(r.err.p999, 3) << what;
          EXPECT_LE(r.err.max, 6) << what;
        } else {
          // Measured (the test prints it): interpolating n.l
          // across a triangle misses its curvature. Bounded loosely so a
          // broken variant still fails.
          EXPECT_LE(r.err.p999, 24) << what;
        }
      }
    }
  }
}

TEST_F(LightModels, GltfRoomWithTwoSpotsUnderAuto) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;

  // The Duck's curved piece goes per pixel on llvmpipe's own profile (its
  // lights cost less so than from tables there: docs/planner.md, "Curved
  // pieces"), and from tables or volumes where those are priced lower.
  const Scene s = load("tests/scenes/gltf_room_spots.json");
  for (const bool free_tables : {false, true}) {
    const RendererDesc desc = free_tables ? test::sizedFreeTables(800, 480) : test::sized(800, 480);
    const char* what = free_tables ? "gltf_room_spots auto, tables" : "gltf_room_spots auto";
    const test::MethodRun r = run(s, Method::automatic, desc);
    test::printRun(what, r);
    EXPECT_LE(r.err.p999, 3 + test::kCrossArchMergeLevels) << what;  // its quads are merged: 4 / 6 on aarch64
    // On the GLES2-minimum rerun one pixel on the Duck measured 17: where the
    // cone's edge crosses a pixel centre, the projected test and the
    // reference's cos >= cos(cutoff) can round to different sides, and such a
    // pixel is off by the whole step there. The bound is this driver's.
    if (!display().caps().minimums) {
      EXPECT_LE(r.err.max, 8) << what;
    }
    EXPECT_LT(r.light_map_bytes, kMemoryGoal) << what;
    if (!halfFloat()) continue;
    auto rr = Renderer::create(display(), s, desc);
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->render(Method::automatic, 0).ok());
    const Plan& plan = *(*rr)->lastPlan();
    if (free_tables) expectNoReferencePasses(plan, what);
    int curved = 0;
    for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
      const SurfacePlan& sp = plan.surfaces[i];
      if (!s.surfaces[i].mesh) {
        EXPECT_EQ(sp.kind, PassKind::merged) << i;  // the room's quads: static lights, the spots' edges soft enough
      } else if (s.surfaces[i].planar) {
        continue;  // the Duck's two small planar pieces: light maps as quads have
      } else if (sp.pass_count > 0) {
        ++curved;
        if (free_tables) {
          EXPECT_TRUE(sp.kind == PassKind::radial || sp.kind == PassKind::volume) << passKindName(sp.kind);
        } else {
          EXPECT_EQ(sp.kind, PassKind::pixel) << passKindName(sp.kind);
        }
      }
    }
    EXPECT_GE(curved, 1) << what;
  }
}

TEST_F(LightModels, ProjectiveTexgenAndTexture2DProjMatchTheirDefinition) {
  // A floor seen from above, a spot over it leaning so that part of the
  // floor lies behind it (q <= 0). Per pixel: the point's (s, t, q) from
  // the definition (spotProjector, tested against OpenGL's bias x scale x
  // projection x view in the unit tests), the cookie sampled there
  // bilinearly on the CPU, against what the shader's lookup returned.
  const Scene scene = test::oneQuadScene({{-4, 0, 3}, {8, 0, 0}, {0, 0, -6}}, {0, 7, 0.01}, {0, 0, 0});
  const Surface& floor = scene.surfaces[0];
  const int w = 200, h = 150, size = 32;
  Light spot;
  spot.type = LightType::spot;
  spot.position = {-0.5, 1, 0.2};
  spot.direction = glm::normalize(glm::dvec3(1, -0.35, 0.15));
  spot.cutoff_deg = 40;
  spot.exponent = 6;
  const glm::dmat4 M = spotProjector(spot, spot.position, size);
  const std::vector<float> cookie = test::fullFromQuadrant(generateCookie(spot.exponent, spot.cutoff_deg, size), size);

  auto target = RenderTarget::create(display(), w, h);
  ASSERT_TRUE(target.ok()) << target.error().message;
  auto prog = buildProgram({"multi.vert.glsl", "projective_debug.frag.glsl", "#define LIGHT_COUNT 0\n#define SPOT_COUNT 1\n"});
  ASSERT_TRUE(prog.ok()) << prog.error().message;
  StateCache cache;
  cache.reset();
  LightShapeCache shapes(display().caps(), display().ext(), ShapeDesc{size, 0, 0});
  const LightShapeCache::Shape* tex = shapes.cookie(spot, cache);
  ASSERT_NE(tex, nullptr);
  const CameraMatrices cm = cameraMatrices(scene.camera, w, h);
  const Buffer vb = test::bindQuadTriangles(cache, floor.quad, glm::vec3(0, 1, 0), *target);
  cache.useProgram(prog->id());
  const glm::mat4 vp(cm.view_proj), mf(M);
  glUniformMatrix4fv(glGetUniformLocation(prog->id(), "u_view_proj"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniformMatrix4fv(glGetUniformLocation(prog->id(), "u_projector"), 1, GL_FALSE, glm::value_ptr(mf));
  glUniform1i(glGetUniformLocation(prog->id(), "u_cookie0"), 1);
  cache.bindTexture(1, tex->texture.id());
  cache.drawArrays(GL_TRIANGLES, 0, 6);
  const Image img = target->readback(cache);
  test::unbindQuadTriangles();
  cache.reset();

  const auto sample = [&](double s, double t) { return test::sampleBilinear(cookie, size, s, t); };

  int compared = 0, behind = 0, lit = 0, worst = 0, worst_term = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto hit = intersectScene(scene, cm, pixelRay(cm, x, y, w, h));
      if (!hit || hit->ab.x < 0.01 || hit->ab.x > 0.99 || hit->ab.y < 0.01 || hit->ab.y > 0.99) continue;
      const glm::dvec4 stq = M * glm::dvec4(hit->p, 1);
      if (std::abs(stq.w) < 0.05) continue;  // at the light's plane the projection has no precision
      ++compared;
      const bool front = stq.w > 0;
      EXPECT_EQ(int(img.at(x, y)[1]), front ? 255 : 0) << x << "," << y;
      if (!front) {
        ++behind;
        EXPECT_EQ(int(img.at(x, y)[0]), 0) << "behind the light at " << x << "," << y;
        continue;
      }
      const double want = sample(stq.x / stq.w, stq.y / stq.w);
      worst = std::max(worst, std::abs(int(img.at(x, y)[0]) - int(std::lround(want * 255))));
      // Inside the cone, away from its edge: the spot term itself.
      const glm::dvec3 l = glm::normalize(hit->p - spot.position);
      const double c = glm::dot(l, spot.direction);
      if (c > std::cos(glm::radians(spot.cutoff_deg - 3))) {
        ++lit;
        worst_term = std::max(worst_term, std::abs(int(img.at(x, y)[0]) - int(std::lround(std::pow(c, spot.exponent) * 255))));
      }
    }
  std::printf("projective texgen: %d pixels (%d behind the light, %d inside the cone): the cookie lookup off by %d, the spot "
              "term by %d levels\n", compared, behind, lit, worst, worst_term);
  EXPECT_GT(compared, 10000);
  EXPECT_GT(behind, 2000);
  EXPECT_GT(lit, 2000);
  EXPECT_LE(worst, 2);  // 8-bit output, the driver's filter weights and f16 texels
  EXPECT_LE(worst_term, 3);
}

TEST_F(LightModels, GeometryBehindTheSpotGetsNoLight) {
  // The spot leans along +x from 1 above the floor: the floor at x < 0 lies
  // behind it (q < 0), where the mirrored projection would fall inside the
  // cone (the point (-2, 0, 0) is 43 degrees off the reversed axis, the
  // cone 50 wide). Lit from above, Lambert would light it; the spot must not.
  const std::string dir = test::tempDir();
  const std::string path = dir + "/behind.json";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(R"({"version": 1, "camera": {"position": [0, 6, 6], "target": [0, 0, 0]}, "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "spot", "position": [0, 1, 0], "direction": [1, -0.3, 0], "cutoff_deg": 50, "exponent": 2,
                "attenuation": [1, 0, 0.2]}],
    "surfaces": [{"quad": {"origin": [-5, 0, 5], "u": [10, 0, 0], "v": [0, 0, -10]}}]})",
             f);
  std::fclose(f);
  auto loaded = assets::loadScene(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Scene s = loaded.value();
  const glm::dvec3 D = glm::normalize(s.lights[0].direction);
  const glm::dvec3 w = glm::dvec3(-2, 0, 0) - s.lights[0].position;
  ASSERT_LT(glm::dot(w, D), 0);
  ASSERT_GT(glm::dot(-glm::normalize(w), D), std::cos(glm::radians(50.0)));  // inside the mirrored cone
  for (Method m : {Method::multi, Method::radial, Method::volume}) {
    const test::MethodRun r = run(s, m);
    test::printRun(methodName(m), r);
    // A 16^3 volume spans this spot's reach over a 10 x 10 floor coarsely
    // (8 levels, the stability table's figure); the others hold.
    if (m != Method::volume) {
      EXPECT_LE(r.err.p999, 2) << methodName(m);
      EXPECT_LE(r.err.max, 3) << methodName(m);
    }
    // The half of the frame that shows x < 0 far from the light: ambient only.
    const CameraMatrices cm = cameraMatrices(s.camera, 800, 480);
    int checked = 0;
    for (int y = 200; y < 480; y += 7)
      for (int x = 0; x < 800; x += 7) {
        auto hit = intersectScene(s, cm, pixelRay(cm, x, y, 800, 480));
        if (!hit || hit->p.x > -0.5) continue;
        ++checked;
        EXPECT_LE(int(r.image.at(x, y)[0]), 26) << methodName(m) << " lit behind the spot at " << x << "," << y;
      }
    EXPECT_GT(checked, 500);
  }
}

TEST_F(LightModels, ASpotWhoseConeMissesEverySurfaceCostsNoPass) {
  // The spot floor-and-wall scene with a third spot pointing up into the
  // empty space above the light (no ceiling): it reaches both surfaces'
  // bounds but its cone meets neither.
  const Scene base = load("tests/scenes/spot_floor_wall.json");
  Scene more = base;
  Light up = base.lights[0];
  up.position = {0, 3.9, -3.5};
  up.direction = {0, 1, 0};
  up.cutoff_deg = 30;
  more.lights.push_back(up);
  for (Method m : {Method::multi, Method::automatic}) {
    auto a = Renderer::create(display(), base, test::sized(400, 240));
    auto b = Renderer::create(display(), more, test::sized(400, 240));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_TRUE((*a)->render(m, 0).ok());
    ASSERT_TRUE((*b)->render(m, 0).ok());
    EXPECT_EQ((*b)->frameCounters().passes, (*a)->frameCounters().passes) << methodName(m);
    const Plan& plan = *(*b)->lastPlan();
    for (const PlannedLight& pl : plan.lights) EXPECT_NE(pl.light, 2) << methodName(m);
    for (std::size_t i = 0; i < plan.surfaces.size(); ++i)
      EXPECT_EQ(plan.surfaces[i].reaching, (*a)->lastPlan()->surfaces[i].reaching) << "the third spot is not even gathered";
    const ImageError e = compareImages((*b)->readback(), (*a)->readback(), {});
    EXPECT_EQ(e.max, 0) << methodName(m);
  }
}

TEST_F(LightModels, WithoutOesTexture3DCurvedMeshesUseRadial) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;

  auto other = [] {
    test::ScopedEnv off("LUCENT_DISABLE_EXTENSIONS", "GL_OES_texture_3D");
    return Display::create();
  }();
  ASSERT_TRUE(other.ok()) << other.error().message;
  ASSERT_FALSE((*other)->caps().hasExtension("GL_OES_texture_3D"));
  if (!(*other)->caps().hasExtension("GL_OES_texture_half_float_linear"))
    GTEST_SKIP() << "8-bit tables send these lights per pixel (the GLES2-minimum rerun)";
  const Scene s = load("tests/scenes/duck_points.json");
  for (Method m : {Method::volume, Method::automatic}) {
    // (auto priced so that it takes tables: on llvmpipe's own profile it
    // draws the duck's curved piece per pixel.)
    const test::MethodRun r = test::runAgainstReference(**other, s, m, test::sizedFreeTables(800, 480));
    ASSERT_TRUE(r.ok) << r.error;
    test::printRun(methodName(m), r);
    EXPECT_LE(r.err.p999, 3) << methodName(m);
    EXPECT_LE(r.err.max, 6) << methodName(m);
    auto rr = Renderer::create(**other, s, test::sizedFreeTables(200, 120));
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->render(m, 0).ok());
    EXPECT_FALSE((*rr)->lightShapes()->volumesAvailable());
    EXPECT_EQ((*rr)->lightShapes()->volumes(), 0);
    int radial = 0;
    for (const PlannedPass& p : (*rr)->lastPlan()->passes) {
      EXPECT_EQ(p.kind, PassKind::radial) << methodName(m);
      ++radial;
    }
    EXPECT_GE(radial, 1);
  }
}

}  // namespace
