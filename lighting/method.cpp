#include "lighting/method.hpp"


namespace lucent::render {

namespace {
// name, unit, planned, light maps, estimated, benched
constexpr MethodInfo kMethods[] = {
    {Method::unlit, "unlit", MethodUnitKind::unlit, false, false, false, true},
    {Method::reference, "reference", MethodUnitKind::reference, false, false, false, true},
    {Method::reference_mediump, "reference_mediump", MethodUnitKind::reference, false, false, false, false},
    {Method::vertex, "vertex", MethodUnitKind::vertex, false, false, false, true},
    {Method::modulate, "modulate", MethodUnitKind::modulate, false, true, false, true},
    {Method::accumulate, "accumulate", MethodUnitKind::accumulate, false, true, false, true},
    {Method::multi, "multi", MethodUnitKind::planned, true, true, true, true},
    {Method::merged, "merged", MethodUnitKind::planned, true, true, true, true},
    {Method::radial, "radial", MethodUnitKind::planned, true, true, false, true},
    {Method::volume, "volume", MethodUnitKind::planned, true, true, false, true},
    {Method::automatic, "auto", MethodUnitKind::planned, true, true, true, true},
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
