// Camera, pixel and orbit conventions (docs/conventions.md).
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
  l.orbit.enabled = false;
  l.position = {9, 9, 9};
  EXPECT_EQ(lightPositionAt(l, 5), glm::dvec3(9, 9, 9));
}

}  // namespace
