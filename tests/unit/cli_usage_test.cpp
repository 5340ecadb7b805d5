// The command line's usage and input errors: exit codes 2 and 3 with one
// clear line, and no output file left behind. None of these reach EGL.
#include <gtest/gtest.h>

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

TEST(CliUsage, NoSubcommandIsUsage) {
  auto r = runLucent({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Usage"), std::string::npos) << r.err;
}

TEST(CliUsage, UnknownMethodPrintsUsage) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/o.png", "--method", "phong"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lucent: --method: unknown method 'phong'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Usage"), std::string::npos) << r.err;
  EXPECT_FALSE(fileExists(dir + "/o.png"));
}

TEST(CliUsage, UnknownFlagPrintsUsage) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/o.png", "--sise", "10x10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--sise"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Usage"), std::string::npos) << r.err;
  EXPECT_FALSE(fileExists(dir + "/o.png"));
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
      const std::string drawn = s["drawn"];
      EXPECT_TRUE(kinds.count(drawn)) << drawn;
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
