// The planned methods (multi, merged, auto) against the reference, and
// footprint clipping. Goldens are always the reference's own output.
#include <cstdio>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "support/gl_fixture.hpp"
#include "support/method_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class Planned : public GlTest {
 protected:
  Scene load(const char* file) {
    auto s = assets::loadScene(test::sourcePath(file));
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s.ok() ? s.value() : Scene{};
  }
  test::MethodRun run(const Scene& s, Method m, RendererDesc d = test::sized(800, 480), int frame = 0) {
    test::MethodRun r = test::runAgainstReference(display(), s, m, d, frame);
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  }
};

TEST_F(Planned, Survey) {
  for (const char* file : {"tests/scenes/lm_floor.json", "tests/scenes/lm_room_32.json",
                           "tests/scenes/lm_room_mixed.json", "tests/scenes/walls.json",
                           "assets/scenes/demo.json"}) {
    for (Method m : {Method::multi, Method::merged, Method::automatic, Method::accumulate}) {
      const test::MethodRun r = run(load(file), m);
      if (m == Method::merged) {
        RendererDesc d = test::sized(800, 480);
        d.merged_f16 = false;
        test::printRun("  rgba8", run(load(file), m, d));
      }
      char what[256];
      std::snprintf(what, sizeof what, "%s %s", file, methodName(m));
      test::printRun(what, r);
    }
  }
}

}  // namespace
