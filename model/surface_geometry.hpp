#pragma once
// The vertex layout every surface draw uses, and the helpers that fill it
// (model/surface_geometry.cpp; drawn by render/methods/frame_context.cpp).
#include <vector>

#include <glm/glm.hpp>

#include "model/scene.hpp"

namespace lucent::render {

// position (3), normal (3), albedo uv (2), the surface's (a, b) (2).
inline constexpr int kFloatsPerVertex = 10;

void appendVertex(std::vector<float>& out, const glm::vec3& p, const glm::vec3& n, const glm::vec2& uv,
                  const glm::vec2& ab);
// Positions are written relative to `origin` (CameraMatrices::origin).
// The rectangle [lo, hi] of a surface's quad, as two triangles.
void appendQuadVertices(std::vector<float>& out, const Surface& s, const glm::dvec3& origin, glm::dvec2 lo,
                        glm::dvec2 hi);
// The surface's own triangles: its quad's two, or its mesh piece's.
void appendSurfaceVertices(std::vector<float>& out, const Surface& s, const glm::dvec3& origin);

}  // namespace lucent::render
