#pragma once
// The accuracy bounds each method's documentation states (docs/accuracy.md,
// "Bounds"), in 8-bit levels against `reference` over a scene's covered
// pixels. The differential test holds every corpus scene to them and the
// sweep counts the scenes over them.
#include <optional>

#include "lighting/method.hpp"

namespace lucent::corpus {

struct Bound {
  int p999 = 3;
  int max = 255;          // 255: no bound on the max
  bool unless_faded = false;  // held only where the plan fades nothing
};

// nullopt: a baseline with no bound (modulate, vertex, reference_mediump).
inline std::optional<Bound> boundFor(render::Method m) {
  using render::Method;
  switch (m) {
    case Method::automatic: return Bound{3, 12, false};  // its error target, on every scene
    case Method::multi:
    case Method::merged: return Bound{3, 255, true};
    case Method::accumulate: return Bound{3, 255, false};  // never fades
    default: return std::nullopt;
  }
}

}  // namespace lucent::corpus
