#pragma once
// What auto prices a plan with, per device (docs/planner.md, "Costs"): the
// time of a pass, a draw call, a fragment and what it does there.
// `lucent calibrate -o PROFILE.json` measures them on the running driver;
// `--profile` (and ViewDesc::profile) gives them to the planner.
#include <string>

namespace lucent::render {

struct CostProfile {
  // Where it was measured (the GL renderer string), or "llvmpipe (built in)".
  std::string name = "llvmpipe (built in)";
  // The built-in values: docs/profiles/llvmpipe.json, the medians of three
  // `lucent calibrate` runs on llvmpipe (Mesa 22.3, LLVM 15) at 800x480.
  double pass_us = 6.663;     // per light pass, besides its draw call: its program, uniforms and state
  double draw_us = 0.967;     // per draw call
  double fragment_ns = 4.151;  // per fragment of a base pass (ambient, a merge's draw), its albedo fetch included
  double blend_ns = 1.773;    // per fragment of an added light pass (depth-equal, blended), apart from its lights
  double fetch_ns = 2.415;    // per map light per fragment: its texgen and map fetch
  double dependent_fetch_ns = 1.899;  // per spot per fragment: its cookie (texture2DProj), over its map
  double pixel_fragment_ns = 6.466;    // per fragment of a per-pixel pass, over a map pass's
  double pixel_light_ns = 3.119;       // per light evaluated per pixel (the lighting contract)
  double merge_texel_ns = 5.775;       // per merged texel and light, when a merge is redone
  // Radial tables (curved pieces): measured apart from the other keys,
  // three later runs of the same kind (docs/planner.md, "Two drivers").
  double radial_fragment_ns = 4.33;  // per fragment of a radial-table pass, over a map pass's
  double radial_light_ns = 5.05;    // per radial-table light per fragment: its distance, table fetch and Lambert
  // Batches (docs/planner.md, "Batches"): per fragment of a light added into
  // the half-float light buffer (accumulate's pass, a batch's quad), its map
  // fetch and blend included. Measured apart, later still.
  double buffer_light_ns = 4.25;
};

}  // namespace lucent::render
