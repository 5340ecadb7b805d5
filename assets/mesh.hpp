#pragma once
// Triangle meshes as the loaders decode them, before they become scene
// surfaces: indexed, in the file's own space, in double precision.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "platform/result.hpp"
#include "model/scene.hpp"

namespace lucent::assets {

struct TriangleMesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> normals;  // unit, one per position (computed when the file has none)
  std::vector<glm::dvec2> uvs;      // one per position, or empty
  std::vector<std::uint32_t> indices;  // 3 per triangle
};

// Refuses non-finite positions, normals or uvs and out-of-range indices;
// `what` names the mesh in messages ("file.drc").
Status validateMesh(const TriangleMesh& mesh, const std::string& what);

// Area-weighted vertex normals from the triangles (zero-area ones add nothing;
// a vertex only they touch gets +z).
void computeNormals(TriangleMesh& mesh);

// positions by m, normals by its inverse transpose (renormalized).
void transformMesh(TriangleMesh& mesh, const glm::dmat4& m);

// The scene file's "transform": translate, rotate_deg (XYZ Euler degrees)
// and scale; applied to a point p as T * Rz * Ry * Rx * S * p, that is scale
// first, then rotate about x, then y, then z, then translate.
struct Transform {
  glm::dvec3 translate{0};
  glm::dvec3 rotate_deg{0};
  glm::dvec3 scale{1};
};
glm::dmat4 transformMatrix(const Transform& t);

// Planar detection (render surfaces from a world-space mesh): triangles are
// grouped into connected pieces (sharing an edge, vertices welded by
// position) whose normals agree within kPlanarAngleDeg and whose vertices lie
// within kPlanarDistance x the mesh's size of one plane (loose enough for
// Draco's default 11-bit positions on a tilted panel: half a step is
// 2.4e-4 of the extent). A piece holding at
// least kPlanarMinShare of the mesh's area becomes a planar surface (its
// least-area bounding rectangle in the plane as the quad); the rest, together, one
// curved surface lit per pixel. Zero-area triangles are dropped.
inline constexpr double kPlanarAngleDeg = 1.0;
inline constexpr double kPlanarDistance = 1e-3;
inline constexpr double kPlanarMinShare = 0.01;
struct SplitStats {
  int planar = 0, curved = 0, dropped_triangles = 0;
};
std::vector<render::Surface> splitPlanar(const TriangleMesh& world, int material,
                                         const std::string& source, SplitStats* stats = nullptr);

}  // namespace lucent::assets
