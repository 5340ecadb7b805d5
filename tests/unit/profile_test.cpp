// Device cost profiles (assets/profile_file.hpp; docs/planner.md, "Costs"):
// what calibrate writes loads back the same, bad files are one-line input
// errors, and the planner's tiles follow the costs it is given.
#include <gtest/gtest.h>

#include "assets/profile_file.hpp"
#include "lighting/planner.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;

TEST(Profile, WhatIsWrittenReadsBack) {
  CostProfile p;
  p.name = "some GPU";
  p.draw_us = 12.5;
  p.fetch_ns = 0.25;
  auto back = assets::parseProfile(assets::profileJson(p), "p.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->name, "some GPU");
  EXPECT_DOUBLE_EQ(back->draw_us, 12.5);
  EXPECT_DOUBLE_EQ(back->fetch_ns, 0.25);
  EXPECT_DOUBLE_EQ(back->pixel_light_ns, p.pixel_light_ns);
  // The repository's calibrated profiles load.
  for (const char* f : {"docs/profiles/llvmpipe.json", "docs/profiles/softpipe.json"})
    EXPECT_TRUE(assets::loadProfile(test::sourcePath(f)).ok()) << f;
}

TEST(Profile, BadFilesAreOneLineInputErrors) {
  const std::string good = assets::profileJson(CostProfile{});
  struct Case {
    std::string text, says;
  };
  // The profile without one key's line.
  const auto without = [&](const std::string& key) {
    std::string t = good;
    const std::size_t at = t.find("\"" + key + "\"");
    return t.erase(at, t.find('\n', at) - at + 1);
  };
  std::string unknown = good, negative = good;
  unknown.insert(unknown.find('{') + 1, "\"drawus\": 1,");
  negative.insert(negative.find("\"fetch_ns\": ") + 12, "-");
  const std::string missing = without("draw_us");
  const std::string old = without("radial_fragment_ns");  // from before the radial keys: calibrate again
  for (const Case& c : {Case{"[1, 2]", "p.json: not a JSON object"}, Case{"{", "p.json: not a JSON object"},
                        Case{unknown, "p.json: drawus: unknown key"},
                        Case{negative, "p.json: fetch_ns: not a finite number >= 0"},
                        Case{missing, "p.json: draw_us: missing"},
                        Case{old, "p.json: radial_fragment_ns: missing (calibrate again: older profiles lack it)"}}) {
    auto r = assets::parseProfile(c.text, "p.json");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().kind, ErrorKind::input);
    EXPECT_EQ(r.error().message.find(c.says), 0u) << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  }
  EXPECT_FALSE(assets::loadProfile("/nonexistent/p.json").ok());
}

TEST(Profile, TilesFollowTheCosts) {
  // Where draws cost nothing the planner cuts more tiles than where they
  // cost a millisecond each (the fragments' costs alike).
  Scene s = test::manyLightFloor(200);
  for (Light& l : s.lights) l.color = glm::dvec3(0.03), l.attenuation = {1, 0, 100};
  PlanDesc cheap, dear;
  cheap.method = dear.method = Method::multi;
  cheap.costs.pass_us = cheap.costs.draw_us = 0;
  dear.costs.pass_us = dear.costs.draw_us = 1000;
  Planner a(s, cheap), b(s, dear);
  EXPECT_GT(a.update(0).totals.tiles, b.update(0).totals.tiles);
}

TEST(Profile, TheCommandLineTakesOneAndNamesABadOne) {
  const std::string dir = test::tempDir();
  const std::string scene = test::sourcePath("tests/scenes/tile_floor_32.json");
  const std::string bad = dir + "/bad.json";
  test::writeFile(bad, "{\"name\": \"x\"}");
  auto r = test::runLucent({"plan", scene, "--profile", bad});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "lucent: " + bad + ": pass_us: missing\n");
  auto ok = test::runLucent({"plan", scene, "--profile", test::sourcePath("docs/profiles/softpipe.json")});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

}  // namespace
