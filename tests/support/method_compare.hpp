#pragma once
// Renders a scene with a method and with `reference` at the same size and
// measures the method's error over covered pixels. The golden is always the
// reference's own output.
#include <cstdint>
#include <cstdio>

#include "platform/display.hpp"
#include "render/image_metrics.hpp"
#include "render/renderer.hpp"

namespace lucent::test {

struct MethodRun {
  bool ok = false;
  std::string error;
  render::ImageError err;
  std::uint64_t passes = 0;
  std::uint64_t draw_calls = 0;
  std::uint64_t fallback_passes = 0;
  std::uint64_t fragments = 0;
  std::size_t light_map_bytes = 0;
  int light_maps = 0;
  double max_u = 0;  // largest map extent
  render::Image image;
  render::Image reference;
};

MethodRun runAgainstReference(Display& display, const render::Scene& scene, render::Method method,
                              const render::RendererDesc& desc, int frame = 0);

void printRun(const char* what, const MethodRun& r);

}  // namespace lucent::test
