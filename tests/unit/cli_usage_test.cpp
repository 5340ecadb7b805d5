// The command line's usage and input errors: exit codes 2 and 3 with one
// clear line, and no output file left behind. None of these reach EGL.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

namespace {

using namespace lucent::test;

const std::string kDemo = sourcePath("assets/scenes/demo.json");

TEST(CliUsage, HelpExitsZero) {
  auto r = runLucent({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("render"), std::string::npos);
  auto s = runLucent({"render", "--help"});
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_NE(s.out.find("--method"), std::string::npos);
}

// Newlines in a command's stderr: a usage error is one line.
int lineCount(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(CliUsage, NoSubcommandIsUsage) {
  auto r = runLucent({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "lucent: a command is required: render, info, plan, kiosk, bench, calibrate, view (see `lucent --help`)\n");
}

TEST(CliUsage, UnknownMethodIsOneLineWithTheNearestName) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/o.png", "--method", "phong"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lucent: --method: expected one of unlit, reference,"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got 'phong'"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_FALSE(fileExists(dir + "/o.png"));
}

TEST(CliUsage, UnknownFlagIsNamedWithTheNearestOption) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/o.png", "--sise", "10x10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "lucent: unknown option '--sise' (did you mean --size?) (see `lucent render --help`)\n");
  EXPECT_FALSE(fileExists(dir + "/o.png"));
}

// Each case of the usage errors a new user met: one line that names the
// word, a near name where there is one, and where the help is.
TEST(CliUsage, UsageErrorsAreOneLineThatNamesTheWord) {
  const std::string dir = tempDir(), out = dir + "/o.png";
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const Case cases[] = {
      {{"render", kDemo, "-o", out, "--method", "aut"}, "got 'aut' (did you mean auto?) (see `lucent render --help`)"},
      {{"render", kDemo}, "lucent: --output is required (see `lucent render --help`)"},
      {{"render", kDemo, "-o", out, "--frames", "0"}, "lucent: --frames: expected 1 to 1000000, got 0 ("},
      {{"render", kDemo, "-o", out, "--frames", "abc"}, "lucent: --frames: expected a whole number, got 'abc' ("},
      {{"render", kDemo, "-o", out, "--frames", "2.5"}, "expected a whole number, got '2.5'"},
      {{"render", kDemo, "-o", out, "--error-target", "x"}, "--error-target: expected a number, got 'x'"},
      {{"render", kDemo, "-o", out, "--map-size", "4"}, "lucent: --map-size: expected 8 to 4096, got 4 ("},
      {{"render", kDemo, "-o", out, "--cookie-size", "100"}, "--cookie-size: expected one of 8, 16, 32, 64, 128, 256, got '100'"},
      {{"render", kDemo, "-o", out, "--map-format", "l9"}, "got 'l9' (did you mean l8?)"},
      {{"kiosk", kDemo, "--fps", "-1"}, "lucent: --fps: expected 0 to 10000, got -1 (see `lucent kiosk --help`)"},
      {{"plan", kDemo, "--frame", "-1"}, "lucent: --frame: expected 0 to 100000000, got -1 (see `lucent plan --help`)"},
      {{"rendr", "x"}, "lucent: unknown command 'rendr' (did you mean render?); one of: render, info, plan,"},
      {{"--hlep"}, "lucent: unknown option '--hlep' (did you mean --help?) (see `lucent --help`)"},
      {{"render", kDemo, "-o", out, "--methd", "auto"}, "lucent: unknown option '--methd' (did you mean --method?) ("},
      {{"render", kDemo, kDemo, "-o", out}, "lucent: unexpected argument '" + kDemo + "' ("},
      {{"render", kDemo, "-o", dir + "/a.jpg"}, "'" + dir + "/a.jpg' must end in .png"},
      {{"render", kDemo, "-o", "-"}, "'-' must end in .png"},
  };
  for (const Case& c : cases) {
    auto r = runLucent(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.says << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(CliUsage, DashIsStandardOutputForThePlan) {
  const std::string dir = tempDir();
  auto a = runLucent({"plan", kDemo});
  auto b = runLucent({"plan", kDemo, "-o", "-"});
  auto c = runLucent({"plan", kDemo, "-o", dir + "/plan.json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_FALSE(fileExists("-"));
  EXPECT_EQ(a.out, b.out);
  EXPECT_TRUE(c.out.empty());
  EXPECT_EQ(readFile(dir + "/plan.json"), a.out);
  EXPECT_EQ(nlohmann::json::parse(a.out).value("budget", 0), 8);
}

TEST(CliUsage, UnknownValuesOfTheSwitchesWarn) {
  auto r = runLucent({"plan", kDemo}, {{"LUCENT_INJECT_OOM", "foo,merged:x"},
                                       {"LUCENT_DISABLE_EXTENSIONS", "bogus,GL_OES_depth24"},
                                       {"LUCENT_GLES2_MINIMUMS", "yes"}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("lucent: warning: LUCENT_INJECT_OOM: 'foo' is not an allocation"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("LUCENT_INJECT_OOM: 'merged:x': the count after ':' is not a whole number"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("LUCENT_DISABLE_EXTENSIONS: 'bogus' is not an extension name"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("GL_OES_depth24"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("LUCENT_GLES2_MINIMUMS: 'yes' is taken as 1"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 4) << r.err;
  auto fine = runLucent({"plan", kDemo}, {{"LUCENT_INJECT_OOM", "all:2,light_map"}, {"LUCENT_GLES2_MINIMUMS", "1"},
                                          {"LUCENT_DISABLE_EXTENSIONS", "all"}});
  EXPECT_EQ(fine.err, "");
}

TEST(CliUsage, BadValues) {
  const std::string dir = tempDir();
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--size", "800by480"}).exit_code, 2);
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--size", "0x480"}).exit_code, 2);
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--frames", "0"}).exit_code, 2);
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--frames", "ten"}).exit_code, 2);
  EXPECT_EQ(runLucent({"render", kDemo}).exit_code, 2);  // -o is required
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--lambert", "sideways"}).exit_code, 2);
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--cookie-size", "48"}).exit_code, 2);
  EXPECT_EQ(runLucent({"render", kDemo, "-o", dir + "/o.png", "--volume-size", "128"}).exit_code, 2);
  EXPECT_FALSE(fileExists(dir + "/o.png"));
}

TEST(CliUsage, BenchNeedsAnOutputAndPlanChecksItsMethod) {
  auto b = runLucent({"bench", kDemo});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("--output"), std::string::npos) << b.err;
  auto p = runLucent({"plan", kDemo, "--method", "modulate"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("plans exist for multi, merged, radial, volume and auto"), std::string::npos) << p.err;
  EXPECT_EQ(runLucent({"plan", "/nonexistent/scene.json"}).exit_code, 3);
}

TEST(CliUsage, PlanNamesEachPassByItsKind) {
  // multi plans 2D-map passes and per-pixel ones, never merges; merged's
  // surfaces are drawn merged or as multi would draw them.
  const std::set<std::string> kinds = {"merged", "map", "radial", "volume", "pixel"};
  for (const char* method : {"multi", "merged", "auto"}) {
    auto r = runLucent({"plan", kDemo, "--method", method});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    int passes = 0;
    for (const auto& s : j["surfaces"]) {
      // auto may draw a surface white: its base pass alone (SurfacePlan::white).
      const std::string drawn = s["drawn"];
      EXPECT_TRUE(kinds.count(drawn) || (drawn == "white" && std::string(method) == "auto")) << drawn;
      for (const auto& pass : s["passes"]) {
        const std::string kind = pass["kind"];
        EXPECT_TRUE(kinds.count(kind)) << kind;
        if (std::string(method) == "multi") {
          EXPECT_TRUE(kind == "map" || kind == "pixel") << kind;
        }
        ++passes;
      }
      if (std::string(method) == "multi") {
        EXPECT_NE(drawn, "merged");
      }
    }
    EXPECT_GT(passes, 0) << method;
  }
}

TEST(CliUsage, PlanNoSplitPacksSevenLightsAPass) {
  // goal_floor_32 at frame 20: 32 lights apart over one floor. auto splits
  // its passes (docs/planner.md, "Split passes"); --no-split packs them as
  // multi does, at most kMaxMultiLights (7) a pass and fewer passes.
  const std::string scene = sourcePath("tests/scenes/goal_floor_32.json");
  const auto passes = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"plan", scene, "--frame", "20"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = runLucent(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json plan = nlohmann::json::parse(r.out);
    std::vector<std::size_t> counts;
    for (const auto& s : plan["surfaces"])
      for (const auto& pass : s["passes"]) counts.push_back(pass["lights"].size());
    return counts;
  };
  const std::vector<std::size_t> split = passes({}), packed = passes({"--no-split"}), multi = passes({"--method", "multi"});
  EXPECT_EQ(packed, multi);
  EXPECT_GT(split.size(), packed.size());
  ASSERT_FALSE(packed.empty());
  EXPECT_LE(*std::max_element(packed.begin(), packed.end()), 7u);
  // Split, no pass holds more than 3 of them (tiles of a few lights, each
  // pass over one to three neighbours).
  ASSERT_FALSE(split.empty());
  EXPECT_LE(*std::max_element(split.begin(), split.end()), 3u);
  EXPECT_GT(std::count(split.begin(), split.end(), 1u), 0);
}

TEST(CliUsage, BadSceneIsExitThreeWithOneLine) {
  const std::string dir = tempDir();
  writeFile(dir + "/bad.json", R"({"version": 1, "lights": [{"type": "point", "position": [0, 1]}]})");
  auto r = runLucent({"render", dir + "/bad.json", "-o", dir + "/o.png"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "lucent: " + dir + "/bad.json: lights[0].position: expected 3 numbers\n");
  EXPECT_FALSE(fileExists(dir + "/o.png"));

  auto m = runLucent({"render", dir + "/missing.json", "-o", dir + "/o.png"});
  EXPECT_EQ(m.exit_code, 3);
  EXPECT_NE(m.err.find(dir + "/missing.json: cannot open"), std::string::npos) << m.err;

  writeFile(dir + "/mesh.json", R"({"version": 1, "surfaces": [{"mesh": "bunny.drc"}]})");
  auto s = runLucent({"render", dir + "/mesh.json", "-o", dir + "/o.png"});
  EXPECT_EQ(s.exit_code, 3);
  EXPECT_EQ(s.err, "lucent: " + dir + "/mesh.json: surfaces[0].mesh: " + dir + "/bunny.drc: cannot open: No such file or directory\n");
}

}  // namespace

TEST(CliUsage, KioskBadOptionsAreUsageErrors) {
  const std::string scene = sourcePath("assets/scenes/kiosk.json");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"kiosk", scene, "--platform", "fbdev"},
        std::vector<std::string>{"kiosk", scene, "--method", "shiny"},
        std::vector<std::string>{"kiosk", scene, "--size", "0x10"},
        std::vector<std::string>{"kiosk", scene, "--swap-interval", "2"},
        std::vector<std::string>{"kiosk", scene, "--stats", "/nonexistent/dir/s.json"},
        std::vector<std::string>{"kiosk", scene, "--screenshot", "/tmp/lucent-unused.png"},
        std::vector<std::string>{"kiosk"}}) {
    auto r = runLucent(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.err;
    EXPECT_NE(r.err.find("lucent: "), std::string::npos) << r.err;
  }
  auto h = runLucent({"kiosk", "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--platform"), std::string::npos);
  auto bad = runLucent({"kiosk", "/nonexistent/scene.json", "--frames", "1"});
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
}
