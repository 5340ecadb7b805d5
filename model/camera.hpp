#pragma once
// Camera and pixel conventions (docs/conventions.md; the GPU origin:
// docs/architecture.md, "Light-map math"), pure math over GLM.
#include <glm/glm.hpp>

#include "model/scene.hpp"

namespace lucent::render {

// Positions on the GPU are relative to the eye rounded to this (world units,
// per axis; a power of two, so the rounding is exact).
inline constexpr double kGpuOriginGrid = 16;

struct CameraMatrices {
  glm::dmat4 view{1.0};
  glm::dmat4 proj{1.0};
  glm::dmat4 view_proj{1.0};
  glm::dmat4 inv_view_proj{1.0};
  // What the GPU is given is relative to `origin` (near the eye): positions as
  // p - origin, and gpu_view_proj = view_proj * translate(origin). Single
  // floats then keep their precision where the image is, however far the
  // scene lies from the world's origin (docs/accuracy.md, "World offsets").
  glm::dvec3 origin{0};
  glm::dmat4 gpu_view_proj{1.0};
  glm::vec3 toGpu(const glm::dvec3& p) const { return glm::vec3(p - origin); }
  // A row r acting on (P, 1), as it acts on (P - origin, 1).
  glm::vec4 rowToGpu(const glm::dvec4& r) const {
    return glm::vec4(glm::dvec4(glm::dvec3(r), r.w + glm::dot(glm::dvec3(r), origin)));
  }
};

CameraMatrices cameraMatrices(const Camera& camera, int width, int height);

struct Ray {
  glm::dvec3 origin{0};
  glm::dvec3 dir{0, 0, -1};  // unit
};

// Window pixels [x0, x1) x [y0, y1), y counted from the bottom (GL's).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double area() const { return double(x1 > x0 ? x1 - x0 : 0) * double(y1 > y0 ? y1 - y0 : 0); }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};
// The box of two boxes' common pixels (empty when they do not meet).
// Inline: tiling asks it of every (tile, light).
inline PixelBox intersect(const PixelBox& a, const PixelBox& b) {
  return {a.x0 > b.x0 ? a.x0 : b.x0, a.y0 > b.y0 ? a.y0 : b.y0, a.x1 < b.x1 ? a.x1 : b.x1, a.y1 < b.y1 ? a.y1 : b.y1};
}
// The pixels whose centres may fall in the projection of the rectangle [lo,
// hi] of a quad's (a, b) parameters: its corners' box and a pixel's margin
// for rounding, within the window. A convex polygon's projection lies in its
// corners' box where every corner is in front of the eye (false otherwise).
bool pixelBoxOf(const CameraMatrices& m, int width, int height, const Quad& quad, glm::dvec2 lo, glm::dvec2 hi,
                PixelBox& box);
// The same for many rectangles of one quad: a point's clip coordinates are
// affine in (a, b), so they are set up once a quad (tiling asks it of every
// light over a surface). pixelBoxOf is one of these.
class QuadPixelBoxes {
 public:
  QuadPixelBoxes(const CameraMatrices& m, int width, int height, const Quad& quad);
  bool operator()(glm::dvec2 lo, glm::dvec2 hi, PixelBox& box) const;

 private:
  glm::dvec4 origin_, u_, v_;  // clip coordinates: origin_ + a u_ + b v_
  double width_, height_;
};

// Whether no point of the convex hull of `points` can be seen: all of them
// are past one of the view volume's six planes (clip space's |x|, |y|, |z|
// <= w). Conservative: a hull that only straddles a corner of the volume
// counts as seen.
bool outsideView(const CameraMatrices& m, const glm::dvec3* points, int count);
// The same for a quad's four corners.
bool quadOutsideView(const CameraMatrices& m, const Quad& quad);
// Whether the sphere (centre, radius) lies wholly past one of those planes.
bool sphereOutsideView(const CameraMatrices& m, const glm::dvec3& centre, double radius);

// NDC of the centre of pixel (x, y), y counted from the top.
glm::dvec2 pixelCenterNdc(int x, int y, int width, int height);

// The view ray through the centre of pixel (x, y), starting on the near plane.
Ray pixelRay(const CameraMatrices& m, int x, int y, int width, int height);

}  // namespace lucent::render
