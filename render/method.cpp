#include "render/method.hpp"

#include <array>
#include <utility>

namespace lucent::render {

namespace {
constexpr std::array<std::pair<Method, const char*>, 11> kNames{{
    {Method::unlit, "unlit"},
    {Method::reference, "reference"},
    {Method::vertex, "vertex"},
    {Method::modulate, "modulate"},
    {Method::accumulate, "accumulate"},
    {Method::merged, "merged"},
    {Method::multi, "multi"},
    {Method::automatic, "auto"},
    {Method::reference_mediump, "reference_mediump"},
    {Method::radial, "radial"},
    {Method::volume, "volume"},
}};
}  // namespace

std::optional<Method> parseMethod(std::string_view name) {
  for (const auto& [m, n] : kNames)
    if (name == n) return m;
  return std::nullopt;
}

bool usesLightMaps(Method m) {
  return m != Method::reference && m != Method::reference_mediump && m != Method::unlit && m != Method::vertex;
}

const char* methodName(Method m) {
  for (const auto& [k, n] : kNames)
    if (k == m) return n;
  return "unknown";
}

}  // namespace lucent::render
