#pragma once
// Shared by the libFuzzer targets: the loaders' documented promises about a
// mesh they return (assets/mesh.hpp), checked so that a broken promise is a
// finding (abort) and not something a sanitizer may or may not notice later.
// Each check touches every value, so nothing the loader made is optimized
// away.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "assets/mesh.hpp"
#include "model/scene.hpp"

namespace lucent::fuzz {

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz: broken loader promise: %s\n", what);
  std::abort();
}

// LUCENT_FUZZ_VERBOSE=1 in the environment: each input's outcome on stderr
// (to see what the seeds reach: run a target on files, not fuzzing).
inline void report(const char* target, const std::string* error) {
  static const bool verbose = std::getenv("LUCENT_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s: %s\n", target, error ? error->c_str() : "accepted");
}

inline bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Returns a sum over the mesh (positions, normals, uvs, indices).
inline double checkMesh(const assets::TriangleMesh& m) {
  if (m.positions.empty()) broken("a mesh with no positions");
  if (m.normals.size() != m.positions.size()) broken("normals are not one per position");
  if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) broken("uvs are neither empty nor one per position");
  if (m.indices.empty() || m.indices.size() % 3 != 0) broken("indices do not make whole triangles");
  double sum = 0;
  for (const glm::dvec3& p : m.positions) {
    if (!finite3(p)) broken("a position is not finite");
    sum += p.x + p.y + p.z;
  }
  for (const glm::dvec3& n : m.normals) {
    const double len = glm::length(n);
    if (!finite3(n) || !(std::abs(len - 1) < 1e-6)) broken("a normal is not of unit length");
    sum += n.x + n.y + n.z;
  }
  for (const glm::dvec2& uv : m.uvs) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) broken("a texture coordinate is not finite");
    sum += uv.x + uv.y;
  }
  for (std::uint32_t i : m.indices) {
    if (i >= m.positions.size()) broken("an index is past the vertices");
    sum += m.positions[i].x;
  }
  return sum;
}

// The same for what the renderer is handed: scene surfaces and materials.
inline double checkScene(const render::Scene& s) {
  if (s.materials.empty()) broken("a scene without the default material");
  double sum = 0;
  for (const render::Material& m : s.materials) {
    if (m.texture) {
      const render::Image& t = *m.texture;
      if (t.width <= 0 || t.height <= 0 || t.rgba.size() != std::size_t(t.width) * std::size_t(t.height) * 4)
        broken("a texture whose size and pixels disagree");
      sum += t.rgba.front() + t.rgba.back();
    }
    sum += m.base_color.x;
  }
  for (const render::Surface& surf : s.surfaces) {
    if (surf.material < 0 || std::size_t(surf.material) >= s.materials.size()) broken("a surface's material does not exist");
    if (!finite3(surf.quad.origin) || !finite3(surf.quad.u) || !finite3(surf.quad.v)) broken("a surface's quad is not finite");
    sum += surf.quad.origin.x;
    if (surf.mesh) {
      if (surf.mesh->vertices.empty() || surf.mesh->vertices.size() % 3 != 0) broken("a surface mesh of no whole triangles");
      for (const render::MeshVertex& v : surf.mesh->vertices) sum += v.position.x + v.normal.y + v.uv.x;
    }
  }
  for (const render::Light& l : s.lights) sum += l.position.x + l.color.x;
  return sum;
}

// Keeps `sum` (and so everything summed) alive.
inline volatile double sink = 0;
inline void keep(double sum) { sink = sum; }

}  // namespace lucent::fuzz
