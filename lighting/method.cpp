#include "lighting/method.hpp"


namespace lucent::render {

namespace {
// name, planned, light maps, estimated, benched
constexpr MethodInfo kMethods[] = {
    {Method::unlit, "unlit", false, false, false, true},
    {Method::reference, "reference", false, false, false, true},
    {Method::reference_mediump, "reference_mediump", false, false, false, false},
    {Method::vertex, "vertex", false, false, false, true},
    {Method::modulate, "modulate", false, true, false, true},
    {Method::accumulate, "accumulate", false, true, false, true},
    {Method::multi, "multi", true, true, true, true},
    {Method::merged, "merged", true, true, true, true},
    {Method::radial, "radial", true, true, false, true},
    {Method::volume, "volume", true, true, false, true},
    {Method::automatic, "auto", true, true, true, true},
};
}  // namespace

std::span<const MethodInfo> methods() { return kMethods; }

const MethodInfo& methodInfo(Method m) {
  for (const MethodInfo& info : kMethods)
    if (info.method == m) return info;
  return kMethods[0];  // not reached: every enumerator has a row (method_test)
}

std::optional<Method> parseMethod(std::string_view name) {
  for (const MethodInfo& info : kMethods)
    if (name == info.name) return info.method;
  return std::nullopt;
}

const char* methodName(Method m) { return methodInfo(m).name; }

std::string methodNames() {
  std::string out;
  for (const MethodInfo& info : kMethods) out += (out.empty() ? "" : ", ") + std::string(info.name);
  return out;
}

std::vector<Method> litMethods() {
  std::vector<Method> out;
  for (const MethodInfo& info : kMethods)
    if (info.method != Method::unlit && info.method != Method::reference) out.push_back(info.method);
  return out;
}

}  // namespace lucent::render
