// The corpus generator (docs/corpus.md): a seed names one scene, every
// scene loads, and the corpus reaches the corners of the scene space the
// distributions promise (checked on the parsed scenes, not on the
// generator's own bookkeeping).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "lighting/light_math.hpp"
#include "support/run_command.hpp"
#include "tools/corpus/scene_corpus.hpp"

namespace {

using namespace lucent;

corpus::CorpusDesc desc(corpus::Tier tier = corpus::Tier::lights) {
  corpus::CorpusDesc d;
  d.root = LUCENT_SOURCE_DIR;
  d.tier = tier;
  return d;
}

TEST(CorpusGenerator, ASeedNamesOneScene) {
  EXPECT_EQ(corpus::generateScene(7, desc()), corpus::generateScene(7, desc()));
  EXPECT_NE(corpus::generateScene(7, desc()), corpus::generateScene(8, desc()));
  // Neighbouring seeds are unrelated scenes, not shifted copies.
  const std::string a = corpus::generateScene(100, desc()), b = corpus::generateScene(101, desc());
  EXPECT_EQ(a.find(b.substr(b.size() / 2, 200)), std::string::npos);
}

TEST(CorpusGenerator, CoversTheSceneSpace) {
  struct Seen {
    int scenes = 0, lights_min = 1 << 30, lights_max = 0, spots = 0, orbits = 0, statics = 0, meshes = 0,
        textured = 0;
    bool cutoff_90 = false, cutoff_small = false, exponent_0 = false, exponent_128 = false;
    bool corner[3] = {false, false, false};
    bool low = false, high = false, in_plane = false, behind = false, dim = false, bright = false;
    bool offset = false;
  } seen;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const std::string text = corpus::generateScene(seed, desc());
    if (!test::haveSharedData() && text.find("/../shared/data/") != std::string::npos) continue;
    auto scene = assets::parseScene(text, test::sourcePath("corpus.json"));
    ASSERT_TRUE(scene.ok()) << "seed " << seed << ": " << scene.error().message;
    ++seen.scenes;
    const int n = int(scene->lights.size());
    seen.lights_min = std::min(seen.lights_min, n);
    seen.lights_max = std::max(seen.lights_max, n);
    seen.meshes += std::any_of(scene->surfaces.begin(), scene->surfaces.end(),
                               [](const render::Surface& s) { return s.mesh != nullptr; });
    for (const render::Material& m : scene->materials) seen.textured += m.texture != nullptr;
    seen.offset |= glm::length(scene->camera.position) > 1000;
    for (const render::Light& l : scene->lights) {
      seen.orbits += l.orbit.enabled;
      seen.statics += l.is_static;
      if (l.type == render::LightType::spot) {
        ++seen.spots;
        seen.cutoff_90 |= l.cutoff_deg == 90;
        seen.cutoff_small |= l.cutoff_deg <= 2;
        seen.exponent_0 |= l.exponent == 0;
        seen.exponent_128 |= l.exponent == 128;
      }
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3& a = l.attenuation;
        seen.corner[k] |= a[k] > 0 && a[(k + 1) % 3] == 0 && a[(k + 2) % 3] == 0;
      }
      // Heights over the quads and brightness c / att(h) at the nearest.
      const glm::dvec3 p = render::lightPositionAt(l, 0);
      double nearest = std::numeric_limits<double>::infinity();
      for (const render::Surface& s : scene->surfaces) {
        if (s.mesh) continue;
        const double h = glm::dot(render::quadNormal(s.quad), p - s.quad.origin);
        seen.in_plane |= std::abs(h) < 1e-4 * (1 + glm::length(p));
        if (h > 0) nearest = std::min(nearest, h);
        if (h < 0) seen.behind = true;
      }
      if (!std::isfinite(nearest)) continue;
      seen.low |= nearest < 0.01;
      seen.high |= nearest > 20;
      const double b = render::maxChannel(l.color) / render::d0For(l.attenuation, nearest);
      seen.dim |= b < 0.01;
      seen.bright |= b > 1000;
    }
  }
  ASSERT_GT(seen.scenes, 300);
  EXPECT_EQ(seen.lights_min, 1);
  EXPECT_GE(seen.lights_max, 60);
  EXPECT_LE(seen.lights_max, 64);
  EXPECT_GT(seen.spots, 100);
  EXPECT_GT(seen.orbits, 100);
  EXPECT_GT(seen.statics, 100);
  EXPECT_GT(seen.textured, 20);
  if (test::haveSharedData()) {
    EXPECT_GT(seen.meshes, 20);
  }
  EXPECT_TRUE(seen.cutoff_90 && seen.cutoff_small && seen.exponent_0 && seen.exponent_128);
  EXPECT_TRUE(seen.corner[0] && seen.corner[1] && seen.corner[2]) << "every corner of the attenuation simplex";
  EXPECT_TRUE(seen.low && seen.high && seen.in_plane && seen.behind);
  EXPECT_TRUE(seen.dim && seen.bright);
  EXPECT_TRUE(seen.offset);
}

TEST(CorpusGenerator, ManyLightsTier) {
  int lo = 1 << 30, hi = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const std::string text = corpus::generateScene(seed, desc(corpus::Tier::many));
    if (!test::haveSharedData() && text.find("/../shared/data/") != std::string::npos) continue;
    auto scene = assets::parseScene(text, test::sourcePath("corpus.json"));
    ASSERT_TRUE(scene.ok()) << "seed " << seed << ": " << scene.error().message;
    lo = std::min(lo, int(scene->lights.size()));
    hi = std::max(hi, int(scene->lights.size()));
  }
  EXPECT_GE(lo, 256);
  EXPECT_LE(hi, 20000);
  EXPECT_GT(hi, 2000);
}

}  // namespace
