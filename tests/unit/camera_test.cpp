// Camera, pixel and orbit conventions (docs/conventions.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <numbers>

#include <gtest/gtest.h>

#include "model/camera.hpp"
#include "model/scene.hpp"

namespace {

using namespace lucent::render;

TEST(Camera, PixelCentreNdc) {
  EXPECT_EQ(pixelCenterNdc(0, 0, 4, 2), glm::dvec2(-0.75, 0.5));
  EXPECT_EQ(pixelCenterNdc(3, 1, 4, 2), glm::dvec2(0.75, -0.5));
}

TEST(Camera, RayThroughCentreLooksAtTarget) {
  Camera c;
  c.position = {1, 2, 3};
  c.target = {-2, 0, 1};
  const auto m = cameraMatrices(c, 5, 3);  // odd: pixel (2, 1) is the centre
  const Ray r = pixelRay(m, 2, 1, 5, 3);
  EXPECT_NEAR(glm::distance(r.dir, glm::normalize(c.target - c.position)), 0.0, 1e-12);
  // The ray starts on the near plane.
  EXPECT_NEAR(glm::distance(r.origin, c.position), c.near, 1e-9);
}

TEST(Camera, TopRowIsUpAndRightIsRight) {
  Camera c;
  c.position = {0, 0, 5};
  c.target = {0, 0, 0};
  const auto m = cameraMatrices(c, 800, 480);
  const Ray top = pixelRay(m, 400, 0, 800, 480);
  const Ray right = pixelRay(m, 799, 240, 800, 480);
  EXPECT_GT(top.dir.y, 0);
  EXPECT_GT(right.dir.x, 0);
  // A point projects back to the pixel whose ray it lies on.
  const glm::dvec3 p = top.origin + 7.0 * top.dir;
  const glm::dvec4 clip = m.view_proj * glm::dvec4(p, 1);
  EXPECT_NEAR(clip.y / clip.w, 1.0 - 0.5 / 480 * 2, 1e-12);
  // Aspect = width / height: the horizontal half-angle is wider.
  const Ray left = pixelRay(m, 0, 240, 800, 480);
  const double hx = std::atan2(-left.dir.x, -left.dir.z);
  const double hy = std::atan2(top.dir.y, -top.dir.z);
  EXPECT_NEAR(std::tan(hx) / std::tan(hy), (799.0 / 800.0) / (479.0 / 480.0) * 800.0 / 480.0, 1e-9);
}

TEST(Camera, GpuCoordinatesAreRelativeToAnOriginNearTheEye) {
  Camera c;
  c.position = {6200.25, 3.5, -8100.75};
  c.target = {6195, 0, -8090};
  c.far = 500;
  const auto m = cameraMatrices(c, 320, 192);
  // The eye rounded to the grid: within half of it, and exact multiples.
  EXPECT_EQ(m.origin, glm::dvec3(6208, 0, -8096));
  EXPECT_EQ(cameraMatrices(Camera{}, 320, 192).origin, glm::dvec3(0)) << "near the world's origin nothing moves";
  // The same clip position for p as the world matrix gives, to double precision.
  const glm::dvec3 p(6190.125, 0.005, -8095.5);
  const glm::dvec4 world = m.view_proj * glm::dvec4(p, 1);
  const glm::dvec4 gpu = m.gpu_view_proj * glm::dvec4(p - m.origin, 1);
  EXPECT_NEAR(glm::distance(world, gpu), 0.0, 1e-9 * glm::length(world));
  EXPECT_EQ(m.toGpu(p), glm::vec3(p - m.origin));
  // A texgen row gives the same value on the relative position, without the
  // 1e4-sized terms a single float would have rounded.
  const glm::dvec4 row(0.25, -3, 0.5, -0.25 * 6190 - 0.5 * -8095 + 7);
  const glm::vec4 r = m.rowToGpu(row);
  const glm::vec3 q = m.toGpu(p);
  EXPECT_NEAR(double(r.x * q.x + r.y * q.y + r.z * q.z + r.w), glm::dot(row, glm::dvec4(p, 1)), 1e-4);
}

// The view volume's test (the planner plans no lights where it fails):
// every pixel ray's points between near and far are inside it, so a point
// on one is never culled; a hull is culled only past one plane.
TEST(Camera, OutsideViewCullsOnlyWhatNoPixelCanShow) {
  Camera c;
  c.position = {0, 2, 0};
  c.target = {0, 2, -5};
  const auto m = cameraMatrices(c, 800, 480);
  for (const auto& [x, y] : {std::pair{0, 0}, {799, 0}, {0, 479}, {799, 479}, {400, 240}}) {
    const Ray r = pixelRay(m, x, y, 800, 480);
    for (const double t : {0.01, 1.0, c.far - c.near - 1}) {
      const glm::dvec3 p = r.origin + t * r.dir;
      EXPECT_FALSE(outsideView(m, &p, 1)) << x << " " << y << " " << t;
      EXPECT_FALSE(sphereOutsideView(m, p, 1e-6)) << x << " " << y << " " << t;
    }
  }
  const auto quad = [](glm::dvec3 o, glm::dvec3 u, glm::dvec3 v) {
    return std::array<glm::dvec3, 4>{o, o + u, o + v, o + u + v};
  };
  // Behind the eye, far to the left, beyond the far plane: culled.
  EXPECT_TRUE(outsideView(m, quad({-5, 0, 5}, {10, 0, 0}, {0, 4, 0}).data(), 4));
  EXPECT_TRUE(outsideView(m, quad({-100, 0, -5}, {10, 0, 0}, {0, 4, 0}).data(), 4));
  EXPECT_TRUE(outsideView(m, quad({-5, 0, -200}, {10, 0, 0}, {0, 4, 0}).data(), 4));
  // A floor that runs from behind the eye to in front of it, and a wall
  // whose corners are each outside a different plane: seen.
  EXPECT_FALSE(outsideView(m, quad({-5, 0, 5}, {10, 0, 0}, {0, 0, -10}).data(), 4));
  EXPECT_FALSE(outsideView(m, quad({-500, -500, -5}, {1000, 0, 0}, {0, 1000, 0}).data(), 4));
  // Spheres: past the left plane by more than the radius, or not.
  EXPECT_TRUE(sphereOutsideView(m, {-100, 2, -5}, 10));
  EXPECT_FALSE(sphereOutsideView(m, {-100, 2, -5}, 100));
  EXPECT_TRUE(sphereOutsideView(m, {0, 2, 10}, 5));
  EXPECT_FALSE(sphereOutsideView(m, {0, 2, 1}, 5));
}

// QuadPixelBoxes rounds each corner's box outwards by a pixel within the
// window; the same as floor(p) - 1 and ceil(p) + 1 clamped, at whole
// coordinates, just off them and far outside.
TEST(Camera, PixelBoxesRoundOutwardsByAPixelWithinTheWindow) {
  Camera cam;
  cam.position = {0, 10, 10};
  cam.target = {0, 0, 0};
  const CameraMatrices m = cameraMatrices(cam, 800, 480);
  const Quad floor{{-10, 0, 10}, {20, 0, 0}, {0, 0, -20}};
  const QuadPixelBoxes boxOf(m, 800, 480, floor);
  const glm::dvec4 o = m.view_proj * glm::dvec4(floor.origin, 1.0), u = m.view_proj * glm::dvec4(floor.u, 0.0),
                   v = m.view_proj * glm::dvec4(floor.v, 0.0);
  int checked = 0;
  for (int i = -40; i <= 80; ++i)
    for (int j = -40; j <= 80; ++j) {
      const glm::dvec2 lo(i / 40.0, j / 40.0), hi(lo.x + 0.0625 * (1 + i % 3), lo.y + 0.0625 * (1 + j % 5));
      PixelBox box;
      if (!boxOf(lo, hi, box)) continue;
      double x_lo = 800, y_lo = 480, x_hi = 0, y_hi = 0;
      for (const glm::dvec2 ab : {lo, glm::dvec2(hi.x, lo.y), glm::dvec2(lo.x, hi.y), hi}) {
        const glm::dvec4 c = o + ab.x * u + ab.y * v;
        const double x = (c.x / c.w * 0.5 + 0.5) * 800, y = (c.y / c.w * 0.5 + 0.5) * 480;
        x_lo = std::min(x_lo, x), y_lo = std::min(y_lo, y), x_hi = std::max(x_hi, x), y_hi = std::max(y_hi, y);
      }
      EXPECT_EQ(box.x0, int(std::clamp(std::floor(x_lo) - 1, 0.0, 800.0)));
      EXPECT_EQ(box.y0, int(std::clamp(std::floor(y_lo) - 1, 0.0, 480.0)));
      EXPECT_EQ(box.x1, int(std::clamp(std::ceil(x_hi) + 1, 0.0, 800.0)));
      EXPECT_EQ(box.y1, int(std::clamp(std::ceil(y_hi) + 1, 0.0, 480.0)));
      ++checked;
    }
  EXPECT_GT(checked, 10000);
  // Corners on whole pixels: floor and ceil leave them, the margin does not.
  const QuadPixelBoxes screen(CameraMatrices{}, 800, 480, Quad{{-1, -1, 0}, {2, 0, 0}, {0, 2, 0}});
  PixelBox box;
  ASSERT_TRUE(screen({0.25, 0.5}, {0.5, 0.75}, box));  // x 200..400, y 240..360
  EXPECT_EQ(box.x0, 199);
  EXPECT_EQ(box.y0, 239);
  EXPECT_EQ(box.x1, 401);
  EXPECT_EQ(box.y1, 361);
  ASSERT_TRUE(screen({-1, 0}, {0, 2}, box));  // past the window's left and top
  EXPECT_EQ(box.x0, 0);
  EXPECT_EQ(box.x1, 1);
  EXPECT_EQ(box.y1, 480);
}

TEST(Orbit, FollowsTheDesignFormula) {
  Light l;
  l.orbit.enabled = true;
  l.orbit.center = {1, 2, 3};
  l.orbit.radius = 2;
  l.orbit.axis = {0, 5, 0};  // normalized by the formula
  l.orbit.period_frames = 8;
  // k = y: e1 = normalize(cross(y, z)) = x, e2 = cross(y, x) = -z.
  auto near = [](glm::dvec3 a, glm::dvec3 b) { return glm::distance(a, b) < 1e-12; };
  EXPECT_TRUE(near(lightPositionAt(l, 0), {3, 2, 3}));
  EXPECT_TRUE(near(lightPositionAt(l, 2), {1, 2, 1}));
  EXPECT_TRUE(near(lightPositionAt(l, 8), {3, 2, 3}));
  // k parallel to z: e1 = normalize(cross(z, x)) = y.
  l.orbit.axis = {0, 0, 1};
  EXPECT_TRUE(near(lightPositionAt(l, 0), {1, 4, 3}));
  // With its basis made once (SceneFrame keeps it), the same bit for bit.
  for (const glm::dvec3 axis : {glm::dvec3(0, 0, 1), glm::dvec3(1, 2, 3), glm::dvec3(0, -1, 0)}) {
    l.orbit.axis = axis;
    const OrbitBasis basis = orbitBasis(axis);
    for (int f = 0; f < 20; ++f) EXPECT_EQ(orbitPositionAt(l.orbit, basis, f), lightPositionAt(l, f));
  }
  l.orbit.enabled = false;
  l.position = {9, 9, 9};
  EXPECT_EQ(lightPositionAt(l, 5), glm::dvec3(9, 9, 9));
}

}  // namespace
