#pragma once
// The method catalogue of DESIGN sections 4 and 5.
#include <optional>
#include <string_view>

namespace lucent::render {

enum class Method { unlit, reference, vertex, modulate, accumulate, merged, multi, automatic };

std::optional<Method> parseMethod(std::string_view name);
const char* methodName(Method m);
// Methods that may draw canonical light maps (merged only in its fallback
// to multi over the merge budget).
bool usesLightMaps(Method m);

}  // namespace lucent::render
