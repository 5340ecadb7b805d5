#pragma once
// The method catalogue of DESIGN sections 4 and 5.
#include <optional>
#include <string_view>

namespace lucent::render {

// reference_mediump: the per-pixel method as an application without
// fragment highp would write it (world positions and lights in mediump);
// the stability table's witness of what mediump loses at large coordinates.
enum class Method { unlit, reference, vertex, modulate, accumulate, merged, multi, automatic, reference_mediump };

std::optional<Method> parseMethod(std::string_view name);
const char* methodName(Method m);
// Methods that may draw canonical light maps (merged only in its fallback
// to multi over the merge budget).
bool usesLightMaps(Method m);

}  // namespace lucent::render
