#pragma once
// The method catalogue of DESIGN sections 4 and 5.
#include <optional>
#include <string_view>

namespace lucent::render {

// reference_mediump: the per-pixel method as an application without
// fragment highp would write it (world positions and lights in mediump);
// the stability table's witness of what mediump loses at large coordinates.
// radial and volume (DESIGN section 5) light every surface from light-
// relative coordinates: an N x 1 falloff table indexed by r^2, or a falloff
// volume (OES_texture_3D; radial without it); the planned methods use them
// for curved pieces, and name them in their plans.
enum class Method { unlit, reference, vertex, modulate, accumulate, merged, multi, automatic, reference_mediump,
                    radial, volume };

std::optional<Method> parseMethod(std::string_view name);
const char* methodName(Method m);
// Methods that may draw canonical light maps (merged only in its fallback
// to multi over the merge budget).
bool usesLightMaps(Method m);

}  // namespace lucent::render
