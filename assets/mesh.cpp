#include "assets/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>

namespace lucent::assets {

using render::MeshVertex;
using render::Surface;

Status validateMesh(const TriangleMesh& mesh, const std::string& what) {
  const auto finite3 = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!finite3(mesh.positions[i]))
      return inputError(what + ": position " + std::to_string(i) + " is not a finite number (NaN or infinity)");
    const glm::dvec3 a = glm::abs(mesh.positions[i]);
    if (std::max({a.x, a.y, a.z}) > render::kMaxCoordinate)
      return inputError(what + ": position " + std::to_string(i) + " is beyond +-2^62, GLES2's highp range");
  }
  for (size_t i = 0; i < mesh.normals.size(); ++i)
    if (!finite3(mesh.normals[i]))
      return inputError(what + ": normal " + std::to_string(i) + " is not a finite number");
  for (size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
      return inputError(what + ": texture coordinate " + std::to_string(i) + " is not a finite number");
  if (mesh.indices.size() % 3 != 0)
    return inputError(what + ": " + std::to_string(mesh.indices.size()) + " indices do not make whole triangles");
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.positions.size())
      return inputError(what + ": index " + std::to_string(i) + " is " + std::to_string(mesh.indices[i]) +
                        ", past the " + std::to_string(mesh.positions.size()) + " vertices");
  if (mesh.indices.empty()) return inputError(what + ": the mesh has no triangles");
  return {};
}

void computeNormals(TriangleMesh& mesh) {
  std::vector<glm::dvec3> n(mesh.positions.size(), glm::dvec3(0));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    // The cross product's length is twice the area: area-weighted as it is.
    const glm::dvec3 face = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    n[a] += face, n[b] += face, n[c] += face;
  }
  for (glm::dvec3& v : n) v = glm::length(v) > 0 ? glm::normalize(v) : glm::dvec3(0, 0, 1);
  mesh.normals = std::move(n);
}

void transformMesh(TriangleMesh& mesh, const glm::dmat4& m) {
  const glm::dmat3 normal_m = glm::transpose(glm::inverse(glm::dmat3(m)));
  for (glm::dvec3& p : mesh.positions) p = glm::dvec3(m * glm::dvec4(p, 1.0));
  for (glm::dvec3& n : mesh.normals) {
    const glm::dvec3 t = normal_m * n;
    n = glm::length(t) > 0 ? glm::normalize(t) : glm::dvec3(0, 0, 1);
  }
  // A mirroring transform turns the triangles inside out: keep them facing
  // the way their normals do (glTF's rule for negative determinants).
  if (glm::determinant(glm::dmat3(m)) < 0)
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

glm::dmat4 transformMatrix(const Transform& t) {
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), t.translate);
  m = glm::rotate(m, glm::radians(t.rotate_deg.z), glm::dvec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(t.rotate_deg.y), glm::dvec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(t.rotate_deg.x), glm::dvec3(1, 0, 0));
  return glm::scale(m, t.scale);
}

namespace {

struct BitsHash {
  std::size_t operator()(const glm::dvec3& p) const {
    std::uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 3; ++i) {
      std::uint64_t b;
      const double v = p[i] == 0 ? 0.0 : p[i];  // -0 welds with +0
      std::memcpy(&b, &v, sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
    return std::size_t(h);
  }
};
struct BitsEqual {
  bool operator()(const glm::dvec3& a, const glm::dvec3& b) const { return a == b; }
};

// The least-area rectangle bounding a piece's triangles in its plane, over
// the directions of its edges (a face's rectangle has one of its sides
// along an edge: walls, panels and box faces fit exactly). At most
// kMaxDirections directions are tried, those of the longest edges.
bool boundingRectangle(const TriangleMesh& m, const std::vector<int>& tris, const glm::dvec3& n,
                       render::Quad& quad) {
  constexpr std::size_t kMaxDirections = 64;
  std::vector<std::pair<double, glm::dvec3>> dirs;  // (length, unit direction)
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 e = m.positions[m.indices[3 * t + (k + 1) % 3]] - m.positions[m.indices[3 * t + k]];
      e -= glm::dot(e, n) * n;
      const double len = glm::length(e);
      if (len > 0) dirs.emplace_back(len, e / len);
    }
  if (dirs.empty()) return false;
  std::sort(dirs.begin(), dirs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const double longest = dirs.front().first;
  std::vector<glm::dvec3> tried;
  double best_area = 1e300;
  for (const auto& [len, e1] : dirs) {
    if (tried.size() == kMaxDirections) break;
    // Directions 90 degrees apart give the same rectangle.
    bool seen = false;
    for (const glm::dvec3& d : tried)
      seen = seen || std::abs(glm::dot(d, e1)) > 1 - 1e-9 || std::abs(glm::dot(glm::cross(n, d), e1)) > 1 - 1e-9;
    if (seen) continue;
    tried.push_back(e1);
    const glm::dvec3 e2 = glm::cross(n, e1);
    glm::dvec2 lo(1e300), hi(-1e300);
    double offset = 0;
    int count = 0;
    for (int t : tris)
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3& p = m.positions[m.indices[3 * t + k]];
        const glm::dvec2 q(glm::dot(p, e1), glm::dot(p, e2));
        lo = glm::min(lo, q), hi = glm::max(hi, q);
        offset += glm::dot(p, n), ++count;
      }
    offset /= count;
    const glm::dvec2 size = hi - lo;
    if (!(size.x > 1e-9 * longest && size.y > 1e-9 * longest) || size.x * size.y >= best_area) continue;
    best_area = size.x * size.y;
    quad.origin = offset * n + lo.x * e1 + lo.y * e2;
    quad.u = size.x * e1;
    quad.v = size.y * e2;  // cross(u, v) along n
  }
  return best_area < 1e300;
}

void appendTriangles(const TriangleMesh& m, const std::vector<int>& tris, const glm::dvec3* flat,
                     render::Mesh& out) {
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = m.indices[3 * t + k];
      MeshVertex v;
      v.position = glm::vec3(m.positions[i]);
      v.normal = glm::vec3(flat ? *flat : m.normals[i]);
      v.uv = m.uvs.empty() ? glm::vec2(0) : glm::vec2(m.uvs[i]);
      out.vertices.push_back(v);
    }
}

}  // namespace

std::vector<Surface> splitPlanar(const TriangleMesh& m, int material, const std::string& source,
                                 SplitStats* stats) {
  SplitStats local;
  SplitStats& st = stats ? *stats : local;
  st = {};
  const size_t nT = m.indices.size() / 3;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::dvec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double size = m.positions.empty() ? 0 : glm::length(hi - lo);

  // Face normals; zero-area triangles are dropped (they light nothing).
  std::vector<glm::dvec3> fn(nT);
  std::vector<double> area(nT);
  std::vector<char> keep(nT, 0);
  double total = 0;
  for (size_t t = 0; t < nT; ++t) {
    const glm::dvec3& a = m.positions[m.indices[3 * t]];
    const glm::dvec3 c = glm::cross(m.positions[m.indices[3 * t + 1]] - a, m.positions[m.indices[3 * t + 2]] - a);
    area[t] = 0.5 * glm::length(c);
    if (!(area[t] > 1e-14 * size * size)) {
      ++st.dropped_triangles;
      continue;
    }
    keep[t] = 1;
    fn[t] = c / (2 * area[t]);
    total += area[t];
  }

  // Welded vertices and the triangles around each edge.
  std::unordered_map<glm::dvec3, std::uint32_t, BitsHash, BitsEqual> weld;
  std::vector<std::uint32_t> wid(m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i)
    wid[i] = weld.emplace(m.positions[i], std::uint32_t(weld.size())).first->second;
  // (edge, triangle) pairs sorted by edge: a triangle's neighbours across
  // an edge are the run of its key (one sort, no per-edge allocations).
  const auto edgeKey = [&](size_t t, int k) {
    std::uint64_t a = wid[m.indices[3 * t + k]], b = wid[m.indices[3 * t + (k + 1) % 3]];
    if (a > b) std::swap(a, b);
    return (a << 32) | b;
  };
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(3 * nT);
  for (size_t t = 0; t < nT; ++t)
    if (keep[t])
      for (int k = 0; k < 3; ++k) edges.emplace_back(edgeKey(t, k), int(t));
  std::sort(edges.begin(), edges.end());
  const auto around = [&](std::uint64_t key) {
    return std::equal_range(edges.begin(), edges.end(), std::make_pair(key, 0),
                            [](const auto& x, const auto& y) { return x.first < y.first; });
  };

  // Grow pieces from seeds: neighbours whose normal is within the angle and
  // whose vertices lie on the seed's plane.
  const double cos_tol = std::cos(glm::radians(kPlanarAngleDeg));
  const double dist_tol = kPlanarDistance * size;
  std::vector<int> piece(nT, -1);
  std::vector<std::vector<int>> pieces;
  for (size_t seed = 0; seed < nT; ++seed) {
    if (!keep[seed] || piece[seed] >= 0) continue;
    const int id = int(pieces.size());
    pieces.emplace_back();
    std::vector<int>& tris = pieces.back();
    const glm::dvec3 n0 = fn[seed];
    const double d0 = glm::dot(n0, m.positions[m.indices[3 * seed]]);
    piece[seed] = id;
    tris.push_back(int(seed));
    for (size_t i = 0; i < tris.size(); ++i) {
      const int t = tris[i];
      for (int k = 0; k < 3; ++k)
        for (auto [it, end] = around(edgeKey(size_t(t), k)); it != end; ++it) {
          const int u = it->second;
          if (piece[u] >= 0 || glm::dot(fn[u], n0) < cos_tol) continue;
          bool on = true;
          for (int j = 0; j < 3 && on; ++j)
            on = std::abs(glm::dot(n0, m.positions[m.indices[3 * u + j]]) - d0) <= dist_tol;
          if (!on) continue;
          piece[u] = id;
          tris.push_back(u);
        }
    }
  }

  std::vector<Surface> out;
  std::vector<int> curved;
  for (size_t p = 0; p < pieces.size(); ++p) {
    const std::vector<int>& tris = pieces[p];
    double a = 0;
    glm::dvec3 n(0);
    for (int t : tris) a += area[t], n += area[t] * fn[t];
    Surface s;
    s.material = material;
    if (a >= kPlanarMinShare * total && glm::length(n) > 0 && boundingRectangle(m, tris, glm::normalize(n), s.quad)) {
      auto mesh = std::make_shared<render::Mesh>();
      const glm::dvec3 flat = glm::normalize(n);
      appendTriangles(m, tris, &flat, *mesh);
      render::buildBvh(*mesh);
      s.mesh = std::move(mesh);
      s.planar = true;
      s.source = source + " piece " + std::to_string(out.size());
      out.push_back(std::move(s));
      ++st.planar;
    } else {
      curved.insert(curved.end(), tris.begin(), tris.end());
    }
  }
  if (!curved.empty()) {
    std::sort(curved.begin(), curved.end());  // file order
    Surface s;
    s.material = material;
    auto mesh = std::make_shared<render::Mesh>();
    appendTriangles(m, curved, nullptr, *mesh);
    render::buildBvh(*mesh);
    glm::dvec3 clo(1e300), chi(-1e300);
    for (const MeshVertex& v : mesh->vertices) clo = glm::min(clo, glm::dvec3(v.position)), chi = glm::max(chi, glm::dvec3(v.position));
    // Only bounds the piece (see Surface): a rectangle through its box's middle.
    const glm::dvec3 ext = glm::max(chi - clo, glm::dvec3(1e-6));
    s.quad.origin = glm::dvec3(clo.x, 0.5 * (clo.y + chi.y), chi.z);
    s.quad.u = glm::dvec3(ext.x, 0, 0);
    s.quad.v = glm::dvec3(0, 0, -ext.z);
    s.mesh = std::move(mesh);
    s.planar = false;
    s.source = source + " piece " + std::to_string(out.size()) + " (curved)";
    out.push_back(std::move(s));
    st.curved = 1;
  }
  return out;
}

}  // namespace lucent::assets
