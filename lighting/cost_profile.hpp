#pragma once
// What auto prices a plan with, per device (docs/planner.md, "Costs"): the
// time of a pass, a draw call, a fragment and what it does. Tiles are cut
// where they save more fragment work than their draws cost.
namespace lucent::render {

struct CostProfile {
  // Per draw call of a light pass: its uniforms, state and the call.
  double draw_us = 20;
  // Per fragment of a blended light pass: raster, the albedo fetch, the blend.
  double fragment_ns = 7;
  // Per light of a map pass, per fragment: its texgen and map fetch.
  double map_light_ns = 2.5;
  // Per light evaluated per pixel (the reference's contract), per fragment.
  double pixel_light_ns = 4;
};

}  // namespace lucent::render
