#pragma once
// Scores one scene of the corpus: every method against `reference` at one
// size, over the pixels the reference covers, in 8-bit levels, as a whole
// and per surface (which surface a pixel shows comes from the CPU
// evaluator's ray cast). The differential test and `lucent bench --corpus`
// both use it; the bounds it is held to are in docs/accuracy.md.
#include <cstddef>
#include <string>
#include <vector>

#include "platform/display.hpp"
#include "model/image.hpp"
#include "lighting/image_metrics.hpp"
#include "lighting/method.hpp"
#include "render/renderer.hpp"
#include "model/scene.hpp"

namespace lucent::corpus {

struct SurfaceScore {
  int surface = -1;
  std::uint64_t pixels = 0;
  int p999 = 0, max = 0;
  // The planned methods: the plan's estimate and bound for this surface.
  double estimated_error = -1;  // -1: no plan
  double error_bound = 0;
  bool faded = false;
  render::PassKind drawn = render::PassKind::map;  // auto's choice
};

struct MethodScore {
  render::Method method = render::Method::reference;
  bool ok = false;
  std::string error;
  render::ImageError err;  // whole frame, covered pixels
  int worst_surface = -1;  // the surface of the worst pixel
  std::vector<SurfaceScore> surfaces;  // those with pixels
  std::size_t light_map_bytes = 0;
  bool faded = false;  // the plan faded a light somewhere (multi, merged, auto)
  std::uint64_t fallback_passes = 0;
  render::Image image;
};

struct SceneScore {
  bool ok = false;
  std::string error;
  std::uint64_t covered = 0;  // pixels the reference covers
  render::Image reference;
  std::vector<MethodScore> methods;
  const MethodScore* find(render::Method m) const;
};

// Methods the corpus holds to the reference: every lit one.
const std::vector<render::Method>& scoredMethods();

// Renders `scene` with reference, then each of `methods`, at frame
// `frame`, on one renderer.
SceneScore scoreScene(Display& display, const render::Scene& scene, const std::vector<render::Method>& methods,
                      const render::RendererDesc& desc, int frame = 0);

}  // namespace lucent::corpus
