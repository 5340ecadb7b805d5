// The stability table's cases (tests/stability, docs/stability.md) with the
// behaviour docs/stability.md reports for them, asserted: large world
// coordinates, where the light-map methods hold, and the 8-bit map fallback.
#include <fstream>

#include <gtest/gtest.h>

#include "support/method_compare.hpp"
#include "support/pixel_compare.hpp"
#include "support/scoped_env.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

class Stability : public test::MethodTest {};

TEST_F(Stability, LargeWorldCoordinatesHoldInEveryMethod) {
  for (const char* file : {"tests/stability/coords_1.json", "tests/stability/coords_10000.json"}) {
    const Scene s = load(file);
    // The golden itself: highp reference against the CPU evaluator.
    auto r = Renderer::create(display(), s, test::sized(400, 240));
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE((*r)->render(Method::reference, 0).ok());
    const test::PixelDiff d = test::compareWithEvaluator(s, (*r)->readback(), 0, 3);
    EXPECT_GE(d.compared, 1000u);
    EXPECT_LE(d.max, 1) << file;

    // The GPU is given positions relative to the eye (docs/accuracy.md,
    // "World offsets"), so even mediump, which on llvmpipe is fp16 and steps
    // by 8 at 10 000, sees the room at 6 units as it sees it at the origin.
    const test::MethodRun m = run(s, Method::reference_mediump, test::sized(400, 240));
    test::printRun(file, m);
    EXPECT_LE(m.err.max, 1) << file;
    // The light-map methods hold too: texgen runs in the vertex shader in
    // highp, and radial's v = (p - L) / R stays within [-1, 1].
    for (Method lm : {Method::accumulate, Method::multi, Method::merged, Method::radial, Method::automatic}) {
      const test::MethodRun x = run(s, lm, test::sized(400, 240));
      EXPECT_LE(x.err.p999, 2) << file << " " << methodName(lm);
      EXPECT_LE(x.err.max, 3) << file << " " << methodName(lm);
    }
  }
}

TEST_F(Stability, EightBitMapsDrawLightsTooBrightForThemPerPixel) {
  auto other = [] {
    test::ScopedEnv off("LUCENT_DISABLE_EXTENSIONS", "GL_OES_texture_half_float_linear");
    return Display::create();
  }();
  ASSERT_TRUE(other.ok()) << other.error().message;
  for (const char* file : {"tests/stability/h_1.json", "tests/stability/h_0.1.json", "tests/stability/h_0.01.json"}) {
    const Scene s = load(file);
    const bool close = std::string(file) != "tests/stability/h_1.json";
    for (Method m : {Method::accumulate, Method::multi, Method::automatic}) {
      const test::MethodRun r = test::runAgainstReference(**other, s, m, test::sized(400, 240));
      ASSERT_TRUE(r.ok) << r.error;
      test::printRun((std::string(file) + " l8 " + methodName(m)).c_str(), r);
      // Before the fallback, l8 accumulate missed h = 0.01's light: 245 levels.
      EXPECT_LE(r.err.p999, 2) << file << " " << methodName(m);
      EXPECT_LE(r.err.max, 3) << file << " " << methodName(m);
      if (m == Method::accumulate) {
        // b = c / h^2: 1 at h = 1 (its map holds it), 100 and 10^4 below.
        if (close) EXPECT_GE(r.fallback_passes, 1u) << file;
        else EXPECT_EQ(r.fallback_passes, 0u) << file;
      }
    }
  }
}

// No light reaching (on or behind the plane, none at all): exactly the
// reference. The degenerate mesh: its zero-area triangles dropped, a floor.
TEST_F(Stability, UnlitCasesMatchTheReferenceExactly) {
  for (const char* file : {"tests/stability/h_0.json", "tests/stability/h_-0.1.json",
                           "tests/stability/no_lights.json", "tests/stability/degenerate.json"}) {
    const Scene s = load(file);
    const bool lit = std::string(file).find("degenerate") != std::string::npos;
    for (Method m : {Method::accumulate, Method::modulate, Method::multi, Method::merged, Method::automatic}) {
      if (lit && m == Method::modulate) continue;  // capped at the albedo under the light's peak
      const test::MethodRun r = run(s, m, test::sized(200, 120));
      EXPECT_LE(r.err.max, lit ? 3 : 0) << file << " " << methodName(m);
    }
  }
}

TEST(StabilityCommand, WritesBothTablesAndRefusesBadInput) {
  const std::string dir = test::tempDir();
  {
    std::ofstream c(dir + "/cases.json");
    c << R"({"cases": [{"name": "h1", "scene": ")" << test::sourcePath("tests/stability/h_1.json")
      << R"(", "why": "because"}, {"name": "empty", "scene": ")" << test::sourcePath("tests/stability/empty.json")
      << R"(", "why": "nothing"}, {"name": "missing", "scene": "nope.json", "why": "refused"}]})";
  }
  auto r = test::runLucent({"bench", "--stability", dir + "/cases.json", "-o", dir + "/t.md", "--size", "80x48"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = test::readFile(dir + "/t.md");
  EXPECT_NE(md.find("## On this driver"), std::string::npos);
  EXPECT_NE(md.find("## On a GLES2-minimum device"), std::string::npos);
  EXPECT_NE(md.find("16 fragment uniform vectors; maps l8"), std::string::npos) << md;
  EXPECT_NE(md.find("| h1 | "), std::string::npos);
  EXPECT_NE(md.find("| empty | 0 | = reference |"), std::string::npos);
  EXPECT_NE(md.find("| missing | - | refused (exit 3) |"), std::string::npos);

  std::ofstream(dir + "/bad.json") << R"({"cases": [{"name": 3}]})";
  auto bad = test::runLucent({"bench", "--stability", dir + "/bad.json", "-o", dir + "/b.md"});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("bad.json: cases[0]: \"name\" must be a string"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::ifstream(dir + "/b.md").good());
  auto two = test::runLucent({"bench", "--stability", dir + "/bad.json", dir + "/bad.json", "-o", dir + "/b.md"});
  EXPECT_EQ(two.exit_code, 2);
}

}  // namespace
