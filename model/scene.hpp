#pragma once
// The renderer's input: a CPU-side scene description in double precision.
// assets/ fills it from files; render/ never reads files. Every GPU resource
// can be rebuilt from it.
#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "model/image.hpp"

namespace lucent::render {

// Positions and extents are refused beyond 2^62: the range GLES 2.0
// guarantees a highp float (section 4.5.2 of the GLSL ES 1.00 spec); past it
// a device may hold infinity, and nothing would be drawn.
inline constexpr double kMaxCoordinate = 4611686018427387904.0;

struct Camera {
  glm::dvec3 position{0, 6, 6};
  glm::dvec3 target{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double fov_y_deg = 60;
  double near = 0.1;
  double far = 100;
};

enum class LightType { point, spot };

struct Orbit {
  bool enabled = false;
  glm::dvec3 center{0, 0, 0};
  double radius = 0;
  glm::dvec3 axis{0, 1, 0};
  double period_frames = 1;
};

struct Light {
  LightType type = LightType::point;
  glm::dvec3 position{0, 0, 0};
  glm::dvec3 direction{0, -1, 0};  // spot only, unit length
  double cutoff_deg = 180;         // spot only, (0, 90]
  double exponent = 0;             // spot only, [0, 128]
  glm::dvec3 color{1, 1, 1};
  glm::dvec3 attenuation{1, 0, 0};  // kc, kl, kq (OpenGL's default)
  bool is_static = false;
  Orbit orbit;
};

// Texture wrap per axis, as GLES2 has them. GLES2 core samples a
// non-power-of-two texture only with clamp on both axes (and no mipmaps);
// the loaders resample the others to powers of two.
enum class Wrap { repeat, clamp, mirror };

struct Material {
  std::string name;
  glm::dvec3 base_color{1, 1, 1};
  // RGBA texture, or null for none (albedo = base_color). Power-of-two
  // unless both wraps are clamp.
  std::shared_ptr<const Image> texture;
  std::string texture_path;
  Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;
};

// A parallelogram origin + a*u + b*v, a, b in [0, 1]; normal cross(u, v).
struct Quad {
  glm::dvec3 origin{0, 0, 0};
  glm::dvec3 u{1, 0, 0};
  glm::dvec3 v{0, 1, 0};
};

// World-space triangles (three vertices each) of a surface from a mesh.
struct MeshVertex {
  glm::vec3 position{0};
  glm::vec3 normal{0, 0, 1};  // unit
  glm::vec2 uv{0};            // texture coordinates as the file gives them
};
// A bounding volume hierarchy over a mesh's triangles, for the CPU
// evaluator's ray casts (the GPU never sees it). Node 0 is the root; an
// inner node's children are the next node and `right`; a leaf holds
// triangles[first, first + count).
struct MeshBvhNode {
  glm::dvec3 lo{0}, hi{0};
  int right = -1;
  int first = 0, count = 0;
};
struct Mesh {
  std::vector<MeshVertex> vertices;  // 3 per triangle
  std::vector<MeshBvhNode> bvh;      // empty: none built (the evaluator tests every triangle)
  std::vector<int> bvh_triangles;
};
// Builds mesh.bvh (median splits on the longest axis, a few triangles a leaf).
void buildBvh(Mesh& mesh);

// A quad, or a piece of a mesh. A planar piece (coplanar, connected
// triangles) keeps in `quad` the rectangle that bounds it in its plane,
// with cross(u, v) along its normal: light maps, texgen, merged textures
// and the planner work on that rectangle exactly as on a quad, while draws
// cover only the triangles. A curved piece (planar = false) is lit per
// pixel; its quad is a box face that only bounds it (for culling).
struct Surface {
  Quad quad;
  int material = 0;  // index into Scene::materials
  glm::dvec2 uv_scale{1, 1};  // quads only; a mesh carries its own uv
  std::shared_ptr<const Mesh> mesh;  // null: the quad itself
  bool planar = true;
  std::string source;  // mesh pieces: "file.glb mesh 2 piece 5", for plan and messages
};

struct Scene {
  std::string path;  // for messages
  Camera camera;
  glm::dvec3 ambient{0, 0, 0};
  std::vector<Light> lights;
  std::vector<Material> materials;  // [0] is the default white material
  std::vector<Surface> surfaces;
  // What the loaders skipped or changed (optional glTF features), one line
  // each, for the app to print.
  std::vector<std::string> warnings;
};

glm::dvec3 quadNormal(const Quad& q);

// The brightest channel of a colour, brightness or irradiance.
inline double maxChannel(const glm::dvec3& c) { return std::max(c.r, std::max(c.g, c.b)); }

// A light's attenuation polynomial kc + kl d + kq d^2 at distance d, with
// attenuation = (kc, kl, kq) (docs/architecture.md, "The lighting contract").
inline double attenuationAt(const glm::dvec3& attenuation, double d) {
  return attenuation.x + attenuation.y * d + attenuation.z * d * d;
}

// Centre and radius of a sphere holding the surface (its quad's, or its
// mesh's vertices for a curved piece).
std::pair<glm::dvec3, double> boundingSphere(const Surface& s);

// (a, b) of the point of a quad's plane nearest p, p ~ origin + a u + b v,
// through the inverse Gram matrix of (u, v) (exact for skewed quads too).
struct QuadParams {
  glm::dmat2 inv_gram{1.0};
};
QuadParams quadParams(const Quad& q);
// Inline: the planner calls it per (surface, light) pair.
inline glm::dvec2 paramsOf(const Quad& q, const QuadParams& qp, const glm::dvec3& p) {
  const glm::dvec3 w = p - q.origin;
  return qp.inv_gram * glm::dvec2(glm::dot(w, q.u), glm::dot(w, q.v));
}
// The quad's point nearest p, for p in its plane (and for rectangles, any p).
glm::dvec3 nearestPointOnQuad(const Quad& q, const glm::dvec3& p);

// Position of `light` at frame f (docs/scene-format.md, "Orbits").
glm::dvec3 lightPositionAt(const Light& light, int frame);
// An orbit's plane, from its axis: e1, e2 (unit, perpendicular to it).
// lightPositionAt's, for callers that place an orbit over many frames.
struct OrbitBasis {
  glm::dvec3 e1{1, 0, 0}, e2{0, 1, 0};
};
OrbitBasis orbitBasis(const glm::dvec3& axis);
// The same as lightPositionAt, bit for bit, with the orbit's basis given.
glm::dvec3 orbitPositionAt(const Orbit& orbit, const OrbitBasis& basis, int frame);

}  // namespace lucent::render
