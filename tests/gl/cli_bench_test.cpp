// `lucent bench` end to end: the CSV's columns, every method, and errors
// measured against the reference (0 for the reference itself).
#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "assets/png.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent::test;

// Splits one CSV line; quoted fields may hold commas.
std::vector<std::string> csvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// llvmpipe's 128-bit path (aarch64 under qemu) filters 8-bit merges and
// light maps coarser (see planned_test.cpp).
const int kCrossArch = std::string(LUCENT_EMULATOR).empty() ? 0 : 2;

TEST(CliBench, CorpusSweepWritesItsTablesRowsAndChart) {
  const std::string dir = tempDir();
  auto r = runLucent({"bench", "--corpus", "2", "--seed", "1000000", "--devices", "driver", "--size", "80x48",
                      "--root", sourcePath("."), "-o", dir + "/a.md", "--csv", dir + "/a.csv", "--chart",
                      dir + "/a.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = readFile(dir + "/a.md");
  EXPECT_NE(md.find("## On this driver"), std::string::npos);
  EXPECT_NE(md.find("| auto | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("](a.png)"), std::string::npos) << "the chart is linked beside the tables";
  std::istringstream in(readFile(dir + "/a.csv"));
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) rows += line.rfind("driver,", 0) == 0;
  EXPECT_EQ(rows, 2 * 9);  // two scenes, every lit method
  auto png = lucent::assets::readPng(dir + "/a.png");
  ASSERT_TRUE(png.ok()) << png.error().message;
  EXPECT_GT(png->width, 400);  // one device: one column of panels
  EXPECT_NE(readFile(dir + "/a.svg").find("<svg"), std::string::npos);
  // Without --csv the chart's rows are a file of its own, gone after.
  auto r2 = runLucent({"bench", "--corpus", "1", "--seed", "1000000", "--devices", "driver", "--size", "80x48",
                       "--root", sourcePath("."), "-o", dir + "/b.md", "--chart", dir + "/b.png"});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(lucent::assets::readPng(dir + "/b.png").ok());
  EXPECT_EQ(readFile(dir + "/b.png.csv"), "");
}

TEST(CliBench, QuickSweepWritesEveryMethodAgainstTheReference) {
  const std::string dir = tempDir();
  const std::string scene = sourcePath("tests/scenes/lm_room_mixed.json");
  auto r = runLucent({"bench", scene, "--quick", "--frames", "2", "--size", "200x120", "-o", dir + "/r.csv",
                      "--chart", dir + "/chart.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The chart: a PNG and an SVG beside it.
  auto png = lucent::assets::readPng(dir + "/chart.png");
  ASSERT_TRUE(png.ok()) << png.error().message;
  EXPECT_GT(png->width, 600);
  EXPECT_NE(readFile(dir + "/chart.svg").find("<svg"), std::string::npos);
  // Not a terminal: no progress, one summary line.
  EXPECT_EQ(r.err.find("bench: [1/"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" rows in "), std::string::npos) << r.err;
  std::istringstream in(readFile(dir + "/r.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = csvLine(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  // The CSV's columns (docs/methods.md, "Speed against accuracy"), its ratios and counts.
  for (const char* c : {"scene", "method", "map_size", "budget", "frame_ms", "max_err", "p999_err", "psnr",
                        "passes", "fragments_shaded", "texel_fetches", "texture_bytes", "map_format", "lights_per_pass", "lights",
                        "unlit_ms", "reference_ms", "ratio_unlit", "ratio_reference", "rmse", "draw_calls",
                        "program_changes", "texture_binds", "resident_bytes", "gl_renderer"})
    EXPECT_TRUE(col.count(c)) << c;
  std::map<std::string, int> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = csvLine(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    const std::string method = f[col["method"]];
    ++rows[method];
    const int max_err = std::stoi(f[col["max_err"]]), p999 = std::stoi(f[col["p999_err"]]);
    EXPECT_GT(std::stod(f[col["frame_ms"]]), 0) << line;
    EXPECT_GT(std::stod(f[col["ratio_unlit"]]), 0) << line;
    EXPECT_GT(std::stoull(f[col["fragments_shaded"]]), 0u) << line;
    if (method == "reference") {
      EXPECT_EQ(max_err, 0) << line;
    } else if (method == "accumulate" || method == "multi" || method == "merged" || method == "auto") {
      // The planner issue's target, except at the sweep's coarsest maps.
      const int map_size = std::stoi(f[col["map_size"]]);
      if (map_size == 0 || map_size >= 128) {
        EXPECT_LE(p999, 3 + kCrossArch) << line;
      }
    }
  }
  for (const char* m : {"unlit", "vertex", "modulate", "accumulate", "multi", "merged", "auto", "reference"})
    EXPECT_GT(rows[m], 0) << m;
}

TEST(CliBench, CalibrateWritesAProfileThatRenderAndBenchTake) {
  // lucent calibrate measures this driver's costs (docs/planner.md,
  // "Costs"); --profile gives them to auto, and the stats name them.
  const std::string dir = tempDir();
  // (At 320x192, the median of 9: smaller, a fragment's cost drowned in the noise of a
  // busy machine, measured 0; of 5, a busy CI run once measured fetch_ns 0 under the
  // GLES2 minimums.)
  auto c = runLucent({"calibrate", "-o", dir + "/p.json", "--size", "320x192", "--frames", "9"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("calibrate: "), std::string::npos) << c.out;
  const nlohmann::json p = nlohmann::json::parse(readFile(dir + "/p.json"));
  EXPECT_FALSE(p["name"].get<std::string>().empty());
  for (const char* k : {"pass_us", "draw_us", "fragment_ns", "blend_ns", "fetch_ns", "dependent_fetch_ns",
                        "pixel_fragment_ns", "pixel_light_ns", "merge_texel_ns", "radial_fragment_ns", "radial_light_ns"})
    EXPECT_GE(p[k].get<double>(), 0) << k;
  EXPECT_GT(p["fragment_ns"].get<double>(), 0);
  EXPECT_GT(p["fetch_ns"].get<double>(), 0);
  const std::string scene = sourcePath("tests/scenes/tile_floor_32.json");
  auto builtin = runLucent({"render", scene, "--size", "160x96", "-o", dir + "/a.png", "--stats", dir + "/a.json"});
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  EXPECT_EQ(nlohmann::json::parse(readFile(dir + "/a.json"))["profile"], "llvmpipe (built in)");
  auto given = runLucent({"render", scene, "--size", "160x96", "-o", dir + "/b.png", "--stats", dir + "/b.json",
                          "--profile", dir + "/p.json"});
  ASSERT_EQ(given.exit_code, 0) << given.err;
  EXPECT_EQ(nlohmann::json::parse(readFile(dir + "/b.json"))["profile"], p["name"]);
  // bench: an auto row a profile, named in its column.
  auto b = runLucent({"bench", scene, "--sweep", "profile", "--profile", dir + "/p.json", "--profile",
                      sourcePath("docs/profiles/softpipe.json"), "--frames", "1", "--size", "160x96", "-o",
                      dir + "/r.csv"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string csv = readFile(dir + "/r.csv");
  EXPECT_NE(csv.find(",softpipe,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;  // the header, two rows
}

TEST(CliBench, BadInputWritesNothing) {
  const std::string dir = tempDir();
  EXPECT_EQ(runLucent({"bench", sourcePath("tests/scenes/lm_floor.json")}).exit_code, 2);  // -o required
  EXPECT_EQ(runLucent({"bench", "-o", dir + "/r.csv"}).exit_code, 2);                      // a scene required
  auto bad = runLucent({"bench", "/nonexistent/scene.json", "-o", dir + "/r.csv"});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("/nonexistent/scene.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(fileExists(dir + "/r.csv"));
}

}  // namespace

namespace {

// On a terminal, a line a row, naming its setting's value.
TEST(CliBench, OnATerminalEachRowSaysItsSetting) {
  const std::string dir = tempDir();
  auto r = runLucentOnTerminal({"bench", sourcePath("tests/stability/h_1.json"), "--quick", "--frames", "1", "--size",
                                "32x16", "--sweep", "default,map_size", "-o", dir + "/r.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("bench: [1/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" multi map_size 32: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" auto default: "), std::string::npos) << r.out;
}

}  // namespace
