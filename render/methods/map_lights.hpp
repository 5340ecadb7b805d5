#pragma once
// What modulate and accumulate share (docs/architecture.md, "Methods"): one
// canonical light map pass per (surface, light), and the lights their maps
// cannot draw (spots, lights too bright for an 8-bit map, curved pieces)
// per pixel instead.
#include <optional>
#include <vector>

#include "lighting/planner.hpp"
#include "render/methods/frame_context.hpp"
#include "render/methods/method_unit.hpp"
#include "lighting/texgen.hpp"

namespace lucent::render {

class MapLights : public MethodUnit {
 public:
  explicit MapLights(FrameContext& ctx);
  // The light-map program and the gather's planner (the makers call it
  // before the unit is used).
  virtual Status init();

 protected:
  // Every light that reaches each surface this frame, from the planner's
  // gather (one set of rules: reach, facing, spots' cones, what a map can
  // draw, the 8-bit brightness rule), placed for its map (placed_), or
  // per pixel (pixel_lights_): spots, lights no map can draw, every light
  // on a curved piece, and those whose map the GL could not make.
  void placeLights();
  const LightOnSurface& placed(int surface, int light) const { return placed_[std::size_t(surface) * nL_ + light]; }
  LightOnSurface& placed(int surface, int light) { return placed_[std::size_t(surface) * nL_ + light]; }
  // Map lights reaching the surface, + its per-pixel passes.
  int lightsReaching(int surface) const;
  // The light-map program with no map: the floor only (white texture, colour 0).
  void useConstantLight(glm::vec3 value);
  // One pass per map light reaching surface s: texgen and c / D0 * scale;
  // clipped to clip_first_'s boxes (accumulate), else the whole surface.
  void drawMapLights(int surface, glm::vec3 scale, bool clip);
  // The surface's per-pixel lights, `floor` + `scale` x their sum, in
  // reference-sized passes.
  Status drawPixelLights(int surface, glm::vec3 floor, glm::vec3 scale);

  const SurfaceProgram* lightmap_ = nullptr;
  std::vector<int> map_lights_;  // point lights
  std::vector<int> clip_first_;  // per (surface, light): a clip box, or -1
  std::vector<float> headroom_;  // accumulate's k per surface, this frame (1 for modulate)

 private:
  std::size_t nL_ = 0;
  // A multi planner without cookies (modulate and accumulate draw spots per
  // pixel), for its gather alone.
  std::optional<Planner> gather_;
  std::vector<LightOnSurface> placed_;          // surfaces x lights, this frame
  std::vector<std::vector<int>> pixel_lights_;  // per surface, this frame
};

// A map-lights unit made and its init() run: modulate's and accumulate's makers.
template <typename Unit>
Result<std::unique_ptr<MethodUnit>> makeMapLightsUnit(FrameContext& ctx) {
  auto unit = std::make_unique<Unit>(ctx);
  if (Status st = unit->init(); !st) return st.error();
  return std::unique_ptr<MethodUnit>(std::move(unit));
}

}  // namespace lucent::render
