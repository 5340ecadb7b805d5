#include "model/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace lucent::render {

CameraMatrices cameraMatrices(const Camera& camera, int width, int height) {
  CameraMatrices m;
  m.view = glm::lookAt(camera.position, camera.target, camera.up);
  m.proj = glm::perspective(glm::radians(camera.fov_y_deg),
                            static_cast<double>(width) / height, camera.near, camera.far);
  m.view_proj = m.proj * m.view;
  m.inv_view_proj = glm::inverse(m.view_proj);
  // The eye rounded to a multiple of kGpuOriginGrid: near the world's
  // origin nothing moves (a floor at y = 0 stays an exact 0, which the
  // shaders' perspective-correct interpolation keeps exact, and a light in
  // its plane stays unlit), and far from it the origin is within half the
  // grid of the eye. The same view about it: no large terms to cancel in
  // single floats.
  m.origin = glm::round(camera.position / kGpuOriginGrid) * kGpuOriginGrid;
  m.gpu_view_proj = m.proj * glm::lookAt(camera.position - m.origin, camera.target - m.origin, camera.up);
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

QuadPixelBoxes::QuadPixelBoxes(const CameraMatrices& m, int width, int height, const Quad& quad)
    : origin_(m.view_proj * glm::dvec4(quad.origin, 1.0)),
      u_(m.view_proj * glm::dvec4(quad.u, 0.0)),
      v_(m.view_proj * glm::dvec4(quad.v, 0.0)),
      width_(width),
      height_(height) {}

bool QuadPixelBoxes::operator()(glm::dvec2 lo, glm::dvec2 hi, PixelBox& box) const {
  const double w = width_, h = height_;
  glm::dvec2 box_lo(w, h), box_hi(0.0);
  const glm::dvec2 corners[4] = {lo, {hi.x, lo.y}, {lo.x, hi.y}, hi};
  for (const glm::dvec2& ab : corners) {
    const glm::dvec4 c = origin_ + ab.x * u_ + ab.y * v_;
    if (!(c.w > 1e-9 * std::abs(c.z) && c.w > 0)) return false;
    const glm::dvec2 px((c.x / c.w * 0.5 + 0.5) * w, (c.y / c.w * 0.5 + 0.5) * h);
    box_lo = glm::min(box_lo, px), box_hi = glm::max(box_hi, px);
  }
  // A pixel is drawn where its centre is inside: a pixel's margin for
  // rounding. floor(p) - 1 and ceil(p) + 1 within [0, size], clamped first
  // so that a conversion rounds them (w and h are whole; p is never NaN:
  // min and max keep the bounds where it would be). Tiling asks it of
  // every light a frame, and floor and ceil were a fifth of it.
  const auto floorLess1 = [](double p, double size) { return int(std::clamp(p, 1.0, size + 1)) - 1; };
  const auto ceilPlus1 = [](double p, double size) {
    const double c = std::clamp(p, -1.0, size - 1);
    const int t = int(c);  // towards 0
    return t + (c > t ? 1 : 0) + 1;
  };
  box.x0 = floorLess1(box_lo.x, w), box.y0 = floorLess1(box_lo.y, h);
  box.x1 = ceilPlus1(box_hi.x, w), box.y1 = ceilPlus1(box_hi.y, h);
  return true;
}

bool pixelBoxOf(const CameraMatrices& m, int width, int height, const Quad& quad, glm::dvec2 lo, glm::dvec2 hi,
                PixelBox& box) {
  return QuadPixelBoxes(m, width, height, quad)(lo, hi, box);
}

bool outsideView(const CameraMatrices& m, const glm::dvec3* points, int count) {
  // Bit 2k: past -w on axis k; bit 2k + 1: past +w. Every point past the
  // same plane: the hull is too.
  unsigned all = 0x3f;
  for (int i = 0; i < count && all != 0; ++i) {
    const glm::dvec4 c = m.view_proj * glm::dvec4(points[i], 1.0);
    unsigned past = 0;
    for (int k = 0; k < 3; ++k) past |= (c[k] < -c.w ? 1u : 0u) << (2 * k) | (c[k] > c.w ? 1u : 0u) << (2 * k + 1);
    all &= past;
  }
  return count > 0 && all != 0;
}

bool quadOutsideView(const CameraMatrices& m, const Quad& q) {
  const glm::dvec3 corners[4] = {q.origin, q.origin + q.u, q.origin + q.v, q.origin + q.u + q.v};
  return outsideView(m, corners, 4);
}

bool sphereOutsideView(const CameraMatrices& m, const glm::dvec3& centre, double radius) {
  // The planes w + x >= 0, w - x >= 0, ... from view_proj's rows
  // (Gribb and Hartmann); a sphere is past one when its centre is more
  // than its radius outside.
  const glm::dmat4 t = glm::transpose(m.view_proj);  // t[r]: row r
  for (int k = 0; k < 3; ++k)
    for (double sign : {1.0, -1.0}) {
      const glm::dvec4 plane = t[3] + sign * t[k];
      const double norm = glm::length(glm::dvec3(plane));
      if (norm > 0 && glm::dot(plane, glm::dvec4(centre, 1.0)) < -radius * norm) return true;
    }
  return false;
}

}  // namespace lucent::render
