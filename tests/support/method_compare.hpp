#pragma once
// Renders a scene with a method and with `reference` at the same size and
// measures the method's error over covered pixels. The golden is always the
// reference's own output.
#include <cstdint>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "lighting/image_metrics.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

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
  int lattice_points = 0;  // distinct mixes among the maps (each has a map per extent class it needs)
  double max_u = 0;  // largest map extent
  int reference_passes = 1;  // the golden's 8-bit roundings: lights / its lights per pass, 1 in a light buffer
  render::Image image;
  render::Image reference;
};

MethodRun runAgainstReference(Display& display, const render::Scene& scene, render::Method method,
                              const render::RendererDesc& desc, int frame = 0);

void printRun(const char* what, const MethodRun& r);

// What a reference of P additive passes may add to a comparison beyond a
// one-pass reference: each pass rounds to the nearest level (+-1/2), so P
// of them land within P / 2 of the exact value, and so within
// floor((P + 1) / 2) levels of the one-pass round(exact) at worst; as a sum of
// P - 1 independent uniform errors (variance 1/12 each), past
// 3.3 sigma = 3.3 sqrt((P - 1) / 12) once in a thousand pixels. P is 1 on
// llvmpipe (32 lights a pass), so these are 0 there; under
// LUCENT_GLES2_MINIMUMS (16 fragment uniform vectors: 3 lights a pass) the
// golden itself needs them.
int referenceRoundingMax(int passes);
int referenceRoundingP999(int passes);
inline int referenceRoundingMax(const MethodRun& r) { return referenceRoundingMax(r.reference_passes); }
inline int referenceRoundingP999(const MethodRun& r) { return referenceRoundingP999(r.reference_passes); }

// llvmpipe's 128-bit path (aarch64 under qemu) filters light maps with
// coarser weights: measured one level more at the 99.9th percentile on
// goal_room_orbit and walls (4 against 3 on x86), in line with the
// cross-architecture figures for sums of map fetches (docs/architecture.md,
// "Measuring").
inline const int kCrossArchLevels = std::string(LUCENT_EMULATOR).empty() ? 0 : 1;
// 8-bit merges hold their values over a headroom of 2, so that coarser
// filtering counts twice: measured p99.9 4 on aarch64 against 2 on x86 on
// goal_room_static (5 against 3 at 80x48).
inline const int kCrossArchMergeLevels = 2 * kCrossArchLevels;

// A GL test that loads scenes from the source tree and runs methods against
// the reference, failing the test on a load or render error.
class MethodTest : public GlTest {
 protected:
  render::Scene load(const char* file) {
    auto s = assets::loadScene(sourcePath(file));
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s.ok() ? s.value() : render::Scene{};
  }
  MethodRun run(const render::Scene& s, render::Method m, render::RendererDesc d = sized(800, 480),
                int frame = 0) {
    MethodRun r = runAgainstReference(display(), s, m, d, frame);
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  }
};

}  // namespace lucent::test
