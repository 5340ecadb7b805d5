// Input validation through the command line: sizes, output
// paths, thousands of lights, coordinates past GLES2's highp range. Each ends
// in its exit code (docs/architecture.md, "Errors and exit codes") with one
// line naming the problem, and
// leaves no output (or temporary file) behind.
#include <algorithm>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "assets/png.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;
using namespace lucent::test;

const std::string kScene = sourcePath("tests/stability/h_1.json");

bool emptyDir(const std::string& dir) { return std::filesystem::is_empty(dir); }

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(CliInput, SizesOutsideOneToTheDeviceLimit) {
  const std::string dir = tempDir();
  struct Case {
    const char* size;
    int code;
    const char* says;
  };
  for (const Case& c : {Case{"0x0", 2, "at least 1"}, Case{"-5x10", 2, "expected WxH"}, Case{"8x", 2, "expected WxH"},
                        Case{"100000x100000", 4, "outside this device's limits (1.."},
                        Case{"16x100000", 4, "outside this device's limits"}}) {
    auto r = runLucent({"render", kScene, "-o", dir + "/o.png", "--size", c.size});
    EXPECT_EQ(r.exit_code, c.code) << c.size << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.size << ": " << r.err;
    EXPECT_TRUE(emptyDir(dir)) << c.size;
  }
  auto b = runLucent({"bench", kScene, "-o", dir + "/b.csv", "--size", "0x4", "--quick"});
  EXPECT_EQ(b.exit_code, 2) << b.err;
}

TEST(CliInput, UnwritableOutputsAreUsageErrorsBeforeAnyWork) {
  const std::string dir = tempDir();
  // A directory as the image; a missing folder; stats that cannot be
  // written (checked before rendering, so no image is left either).
  const std::string folder = tempDir() + "/image.png";  // a folder, named as an image
  std::filesystem::create_directory(folder);
  auto a = runLucent({"render", kScene, "-o", folder, "--size", "8x8"});
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find(folder + ": is a directory"), std::string::npos) << a.err;
  auto b = runLucent({"render", "no-such-scene.json", "-o", dir + "/missing/o.png"});
  EXPECT_EQ(b.exit_code, 2) << "the output is checked before the scene is read: " << b.err;
  EXPECT_NE(b.err.find("missing/o.png: cannot write: No such file or directory"), std::string::npos) << b.err;
  auto c = runLucent({"render", kScene, "-o", dir + "/o.png", "--size", "8x8", "--stats", dir + "/nope/s.json"});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(lines(c.err), 1) << c.err;
  EXPECT_TRUE(emptyDir(dir)) << "no image, no temporary file";
  auto d = runLucent({"bench", kScene, "-o", dir + "/x/r.csv", "--quick"});
  EXPECT_EQ(d.exit_code, 2) << d.err;
  auto e = runLucent({"bench", "--stability", sourcePath("tests/stability/cases.json"), "-o", dir});
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_TRUE(emptyDir(dir));
}

TEST(CliInput, CoordinatesPastTheHighpRangeAreRefused) {
  const std::string dir = tempDir();
  auto base = nlohmann::json::parse(readFile(kScene));
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* says;
  };
  for (const Case& c : {Case{"quad", [](nlohmann::json& j) { j["surfaces"][0]["quad"]["u"][0] = 1e19; },
                             "surfaces[0].quad.u[0]: beyond +-2^62"},
                        Case{"light", [](nlohmann::json& j) { j["lights"][0]["position"][1] = -1e30; },
                             "lights[0].position[1]: beyond +-2^62"},
                        Case{"camera", [](nlohmann::json& j) { j["camera"]["position"][2] = 1e300; },
                             "camera.position[2]: beyond +-2^62"}}) {
    nlohmann::json j = base;
    c.edit(j);
    writeFile(dir + "/s.json", j.dump());
    auto r = runLucent({"render", dir + "/s.json", "-o", dir + "/o.png", "--size", "8x8"});
    EXPECT_EQ(r.exit_code, 3) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.what << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(fileExists(dir + "/o.png"));
  }
}

TEST(CliInput, ThousandsOfLightsRenderInEveryMethod) {
  const std::string dir = tempDir();
  auto j = nlohmann::json::parse(readFile(kScene));
  j["lights"] = nlohmann::json::array();
  for (int i = 0; i < 3000; ++i)
    j["lights"].push_back({{"type", "point"},
                           {"position", {(i % 60) / 6.0 - 5, 0.5 + (i % 13) / 10.0, (i / 60) / 5.0 - 5}},
                           {"color", {0.01, 0.01, 0.01}},
                           {"attenuation", {0, 0, 1}}});
  writeFile(dir + "/many.json", j.dump());
  for (const char* m : {"reference", "reference_mediump", "vertex", "modulate", "accumulate", "merged", "multi",
                        "auto"}) {
    auto r = runLucent({"render", dir + "/many.json", "-o", dir + "/o.png", "--size", "64x40", "--method", m,
                        "--stats", dir + "/s.json"});
    ASSERT_EQ(r.exit_code, 0) << m << ": " << r.err;
    auto img = assets::readPng(dir + "/o.png");
    ASSERT_TRUE(img.ok());
    int lit = 0;
    for (size_t i = 0; i < img->rgba.size(); i += 4) lit += img->rgba[i] > 20;
    const std::string method = m;
    if (method == "multi" || method == "auto" || method == "merged") {
      // The planned methods keep their pass budget (8 a surface) and fade
      // the rest: 3000 equal lights mostly fade, and the stats say by how
      // much (the bound is a sum of the faded peaks) instead of hiding it.
      // The base pass is drawn on its own where the first pass's footprints
      // cover less than half of the floor (docs/planner.md, "Footprints").
      const auto st = nlohmann::json::parse(readFile(dir + "/s.json"));
      if (st["batched"].get<int>() > 0) {
        // auto with a half-float light buffer batches them (docs/planner.md,
        // "Batches"): every light drawn, none faded, in one map's draw
        // between the base pass and the adding pass.
        EXPECT_EQ(method, "auto");
        EXPECT_EQ(st["batched"].get<int>(), 3000) << m;
        EXPECT_EQ(st["faded"].get<int>(), 0) << m;
        EXPECT_EQ(st["passes"].get<int>(), 3) << m;
        EXPECT_GT(lit, 64 * 40 / 4) << m << ": the floor is lit";
        continue;
      }
      EXPECT_GE(st["passes"].get<int>(), 8) << m;
      EXPECT_LE(st["passes"].get<int>(), 8 + 1) << m;
      EXPECT_GT(st["faded"].get<int>(), 2000) << m;
      EXPECT_GT(st["error_bound"].get<double>(), 1000) << m;
    } else {
      EXPECT_GT(lit, 64 * 40 / 4) << m << ": the floor is lit";
    }
  }
}

}  // namespace

namespace {

// What ran, on one line; --stats - to standard output, the same JSON as
// the file; and a warning for each option the method does not read.
TEST(CliInput, RenderSaysWhatRanAndWarnsOfOptionsThatDoNothing) {
  const std::string dir = tempDir();
  auto a = runLucent({"render", kScene, "-o", dir + "/a.png", "--size", "16x8", "--method", "multi", "--stats", "-"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_FALSE(fileExists("-"));
  EXPECT_EQ(a.err.rfind("lucent: multi, 16x8, 1 frame, ", 0), 0u) << a.err;
  EXPECT_NE(a.err.find(" passes: " + dir + "/a.png\n"), std::string::npos) << a.err;
  EXPECT_EQ(lines(a.err), 1) << a.err;
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j.value("rendered_method", ""), "multi");
  EXPECT_EQ(j.value("width", 0), 16);

  auto b = runLucent({"render", kScene, "-o", dir + "/b.png", "--size", "16x8", "--method", "multi", "--lambert",
                      "vertex", "--tessellate", "4", "--error-target", "2", "--budget", "3"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.err.find("lucent: warning: --tessellate does nothing with multi (it applies to vertex)\n"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("lucent: warning: --lambert does nothing with multi in a scene without curved pieces"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("lucent: warning: --error-target does nothing with multi (it applies to auto)\n"), std::string::npos) << b.err;
  EXPECT_EQ(b.err.find("--budget"), std::string::npos) << "multi plans within --budget: " << b.err;
  EXPECT_EQ(lines(b.err), 4) << b.err;

  auto c = runLucent({"render", kScene, "-o", dir + "/c.png", "--size", "16x8", "--method", "vertex", "--tessellate", "4"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.err.find("warning"), std::string::npos) << c.err;
}

TEST(CliInput, KioskWarnsOfOtherPlatformsOptions) {
  auto r = runLucent({"kiosk", kScene, "--frames", "2", "--fps", "0", "--size", "16x8", "--mode", "800x480",
                      "--fullscreen", "--method", "modulate", "--profile", sourcePath("docs/profiles/llvmpipe.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("lucent: warning: --mode does nothing on surfaceless (it applies to kms)\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lucent: warning: --fullscreen does nothing on surfaceless (it applies to x11 and wayland)\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lucent: warning: --profile does nothing with modulate"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(" shown"), std::string::npos) << "offscreen, nothing is shown: " << r.err;
}

}  // namespace

namespace {

// render --compare: the reference at the same frame, its figures on one
// line; --diff's heat map; --fail-above as a check (exit 1 past it).
TEST(CliInput, RenderComparesWithTheReference) {
  const std::string dir = tempDir();
  auto same = runLucent({"render", kScene, "-o", dir + "/r.png", "--size", "32x16", "--method", "reference", "--compare"});
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.err.find("lucent: against reference: max 0, p99.9 0, RMSE 0.000, PSNR inf (identical) over "),
            std::string::npos) << same.err;

  auto off = runLucent({"render", kScene, "-o", dir + "/u.png", "--size", "32x16", "--method", "unlit", "--diff",
                        dir + "/d.png", "--fail-above", "3"});
  EXPECT_EQ(off.exit_code, 1) << off.err;
  EXPECT_NE(off.err.find("is above --fail-above 3\n"), std::string::npos) << off.err;
  EXPECT_NE(off.err.find("; difference: " + dir + "/d.png"), std::string::npos) << off.err;
  // Both images are written either way: the check is the exit code.
  auto img = assets::readPng(dir + "/u.png");
  auto heat = assets::readPng(dir + "/d.png");
  ASSERT_TRUE(img.ok() && heat.ok());
  EXPECT_EQ(heat->width, 32);
  EXPECT_EQ(heat->height, 16);
  // unlit misses the light by far more than a level somewhere: that pixel is not black.
  bool lit = false;
  for (size_t i = 0; i < heat->rgba.size(); i += 4) lit = lit || heat->rgba[i] + heat->rgba[i + 1] + heat->rgba[i + 2] > 200;
  EXPECT_TRUE(lit);

  auto held = runLucent({"render", kScene, "-o", dir + "/m.png", "--size", "32x16", "--method", "multi", "--fail-above", "255"});
  EXPECT_EQ(held.exit_code, 0) << held.err;
  EXPECT_NE(held.err.find("lucent: against reference: "), std::string::npos) << held.err;
}

}  // namespace
