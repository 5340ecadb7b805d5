#pragma once
// The method catalogue (docs/architecture.md, "Methods"): one table in
// method.cpp says, per method, its name and what kind of method it is. The
// command line's lists, bench's rows, the stability table's columns and the
// API's names are all read from it.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::render {

// reference_mediump: the per-pixel method as an application without
// fragment highp would write it (world positions and lights in mediump);
// the stability table's witness of what mediump loses at large coordinates.
// radial and volume light every surface from light-relative coordinates: an
// N x 1 falloff table indexed by r^2, or a falloff volume (OES_texture_3D;
// radial without it); the planned methods use them for curved pieces, and
// name them in their plans.
enum class Method { unlit, reference, vertex, modulate, accumulate, merged, multi, automatic, reference_mediump,
                    radial, volume };

// The unit that draws a method (render/methods/): a method of its own, or
// one of a family that shares a drawer (reference and reference_mediump;
// every planned method). The renderer makes one of each, in this order.
enum class MethodUnitKind { unlit, reference, modulate, accumulate, vertex, planned };
inline constexpr int kMethodUnitKinds = 6;

struct MethodInfo {
  Method method;
  const char* name;
  // How it is made: the unit that draws it.
  MethodUnitKind unit;
  // Drawn from a Planner's plan (lighting/planner.hpp): its passes, fades and
  // estimates are inspectable with `lucent plan`.
  bool planned;
  // May draw canonical light maps, cookies, tables or volumes (merged only
  // in its fallback to multi over the merge budget); its frames report
  // their bytes.
  bool light_maps;
  // Its plan's per-surface estimate is held to the measured error
  // (docs/accuracy.md): the planners of 2D maps and merges.
  bool estimated;
  // A row of `lucent bench`'s sweep (reference_mediump is measured only by
  // the stability table and the corpus).
  bool benched;
};

// Every method, in the order lists show them: the references, then the
// light-map methods from the simplest, auto last.
std::span<const MethodInfo> methods();
const MethodInfo& methodInfo(Method m);

std::optional<Method> parseMethod(std::string_view name);
const char* methodName(Method m);
inline bool usesLightMaps(Method m) { return methodInfo(m).light_maps; }
inline bool isPlanned(Method m) { return methodInfo(m).planned; }
// "unlit, reference, ...": the names, for help texts and messages.
std::string methodNames();
// Every method that lights the scene but reference itself: what is measured
// against it (the stability table's columns, the corpus' methods).
std::vector<Method> litMethods();

}  // namespace lucent::render
