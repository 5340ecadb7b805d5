// The differential test over the random scene corpus (docs/corpus.md,
// docs/accuracy.md): fixed seeds at a small size, every lit method against
// `reference` on the same device, each held to the bound its documentation
// states (tools/corpus/bounds.hpp), and `reference` against the CPU
// evaluator on every fifth seed. A failing seed prints the seed, the
// method, the surface and the figures, and writes the scene file to
// corpus-failures/ in the test's working folder (render it with
// `lucent render corpus-failures/seed-N.json -o out.png --method M`).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "support/gl_fixture.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"
#include "tools/corpus/bounds.hpp"
#include "tools/corpus/corpus_score.hpp"
#include "tools/corpus/scene_corpus.hpp"

#ifndef LUCENT_CORPUS_SEEDS
#define LUCENT_CORPUS_SEEDS 150
#endif

namespace {

using namespace lucent;
using render::Method;

// The CI seeds are 1..N; the sweep's (docs/accuracy.md) start at 1000000.
constexpr int kSeeds = LUCENT_CORPUS_SEEDS;
#ifdef LUCENT_SANITIZE
constexpr int kChunk = 5;  // shaders compile uncached there: keep each test well inside its timeout
#else
constexpr int kChunk = 10;
#endif
constexpr int kWidth = 160, kHeight = 96;

std::string writeFailure(std::uint64_t seed, const std::string& text) {
  std::filesystem::create_directories("corpus-failures");
  const std::string path = "corpus-failures/seed-" + std::to_string(seed) + ".json";
  std::ofstream(path) << text;
  return std::filesystem::absolute(path).string();
}

// The ratchet (docs/accuracy.md, "Known failures"): (seed, method) pairs
// measured over their bound when this test came in, each held to the
// figures it had then instead, until a fix brings it within its bound.
struct Known {
  int p999 = 0, max = 0;
};
const std::map<std::pair<int, std::string>, Known>& knownFailures() {
  static const std::map<std::pair<int, std::string>, Known> known = [] {
    std::map<std::pair<int, std::string>, Known> out;
    std::ifstream in(test::sourcePath("tests/corpus/known_failures.txt"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      int seed = 0;
      std::string method;
      Known k;
      if (ls >> seed >> method >> k.p999 >> k.max) out[{seed, method}] = k;
    }
    return out;
  }();
  return known;
}

// Seeds whose scene names a file of ../shared/data, where a clone lacks it.
bool sharedDataMissing(const std::string& text) {
  return text.find("/../shared/data/") != std::string::npos && !test::haveSharedData();
}

void checkSeed(Display& display, std::uint64_t seed, const std::vector<Method>& methods, bool against_cpu) {
  corpus::CorpusDesc cd;
  cd.root = LUCENT_SOURCE_DIR;
  const std::string text = corpus::generateScene(seed, cd);
  if (sharedDataMissing(text)) {
    std::printf("seed %llu: skipped, ../shared/data is missing\n", static_cast<unsigned long long>(seed));
    return;
  }
  const std::string what = "seed " + std::to_string(seed) + " (" + corpus::describeScene(seed, cd) + ")";
  auto scene = assets::parseScene(text, cd.root + "/corpus-" + std::to_string(seed) + ".json");
  ASSERT_TRUE(scene.ok()) << what << ": " << scene.error().message << "; scene in " << writeFailure(seed, text);
  const corpus::SceneScore score = corpus::scoreScene(display, *scene, methods, test::sized(kWidth, kHeight), 0);
  ASSERT_TRUE(score.ok) << what << ": " << score.error << "; scene in " << writeFailure(seed, text);
  bool failed = false;
  for (const corpus::MethodScore& ms : score.methods) {
    if (!ms.ok) {
      ADD_FAILURE() << what << ": " << render::methodName(ms.method) << " failed: " << ms.error;
      failed = true;
      continue;
    }
    const auto bound = corpus::boundFor(ms.method);
    if (!bound || (bound->unless_faded && ms.faded)) continue;
    const auto known = knownFailures().find({int(seed), render::methodName(ms.method)});
    if (ms.err.p999 <= bound->p999 && ms.err.max <= bound->max) {
      if (known != knownFailures().end())
        std::printf("%s: %s is within its bound now (p99.9 %d, max %d): take it off the known failures\n",
                    what.c_str(), render::methodName(ms.method), ms.err.p999, ms.err.max);
      continue;
    }
    if (known != knownFailures().end()) {
      std::printf("%s: %s known failure: p99.9 %d max %d (held to %d / %d)\n", what.c_str(),
                  render::methodName(ms.method), ms.err.p999, ms.err.max, known->second.p999, known->second.max);
      if (ms.err.p999 <= known->second.p999 && ms.err.max <= known->second.max) continue;
    }
    failed = true;
    ADD_FAILURE() << what << ": " << render::methodName(ms.method) << " p99.9 " << ms.err.p999 << " max "
                  << ms.err.max << " (bound " << bound->p999 << " / " << bound->max << "), worst pixel ("
                  << ms.err.worst_x << ", " << ms.err.worst_y << ") on surface " << ms.worst_surface << " of "
                  << scene->surfaces.size() << ", " << score.covered << " pixels covered";
  }
  if (against_cpu) {
    // The golden of every comparison above is the GPU reference; it is held
    // to the double-precision evaluator here.
    const test::PixelDiff d = test::compareWithEvaluator(*scene, score.reference, 0);
    if (d.compared > 0 && (d.p999 > 1 || d.max > 2)) {
      failed = true;
      ADD_FAILURE() << what << ": reference against the CPU evaluator: p99.9 " << d.p999 << " max " << d.max
                    << " over " << d.compared << " pixels; " << d.worst;
    }
  }
  if (failed) std::printf("%s: scene in %s\n", what.c_str(), writeFailure(seed, text).c_str());
}

class Corpus : public test::GlTest, public ::testing::WithParamInterface<int> {};

TEST_P(Corpus, EveryMethodWithinItsBound) {
  const int first = 1 + GetParam() * kChunk;
  for (int seed = first; seed < first + kChunk && seed <= kSeeds; ++seed)
    checkSeed(display(), std::uint64_t(seed), corpus::scoredMethods(), seed % 5 == 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, Corpus, ::testing::Range(0, (kSeeds + kChunk - 1) / kChunk),
                         [](const ::testing::TestParamInfo<int>& i) {
                           const int first = 1 + i.param * kChunk;
                           return "seeds_" + std::to_string(first) + "_" +
                                  std::to_string(std::min(first + kChunk - 1, kSeeds));
                         });

// Root causes the sweep (docs/accuracy.md) found, each on the sweep seed
// that showed it, at the sweep's size: held to the bounds of every method.
class CorpusRootCauses : public test::GlTest {
 protected:
  static corpus::SceneScore score(std::uint64_t seed, render::Scene& scene) {
    corpus::CorpusDesc cd;
    cd.root = LUCENT_SOURCE_DIR;
    auto parsed = assets::parseScene(corpus::generateScene(seed, cd), cd.root + "/corpus-" + std::to_string(seed) + ".json");
    EXPECT_TRUE(parsed.ok());
    if (!parsed.ok()) return {};
    scene = *parsed;
    return corpus::scoreScene(display(), scene, {Method::automatic, Method::accumulate, Method::multi},
                              test::sized(320, 192), 0);
  }
  static void expectWithinBounds(std::uint64_t seed, const corpus::SceneScore& sc) {
    ASSERT_TRUE(sc.ok) << seed << ": " << sc.error;
    for (const corpus::MethodScore& ms : sc.methods) {
      const auto bound = corpus::boundFor(ms.method);
      ASSERT_TRUE(ms.ok && bound) << seed << " " << render::methodName(ms.method);
      if (bound->unless_faded && ms.faded) continue;
      EXPECT_LE(ms.err.p999, bound->p999) << seed << " " << render::methodName(ms.method);
      EXPECT_LE(ms.err.max, bound->max) << seed << " " << render::methodName(ms.method);
    }
  }
};

TEST_F(CorpusRootCauses, ClippedPassesLightOnlyTheirSurfacesPixels) {
  // A light 0.01 above a box's top, at its edge: footprint-clipped passes
  // drawn as rectangles of their own vertices (GL_LEQUAL with a depth
  // offset) lit a pixel of the neighbour twice (auto max 19, 17).
  for (std::uint64_t seed : {1000048u, 1000153u}) {
    render::Scene scene;
    expectWithinBounds(seed, score(seed, scene));
  }
}

TEST_F(CorpusRootCauses, ASaturatedChannelDoesNotHideAnothersTexels) {
  // A light 2.5 in red and 9 in green and blue over a floor: its maps'
  // filtering was judged at the brightest channel, saturated everywhere,
  // so one texel spanned the floor and red's peak was 10% dark (auto,
  // accumulate and multi p99.9 22).
  render::Scene scene;
  expectWithinBounds(1000501, score(1000501, scene));
}

TEST_F(CorpusRootCauses, ASpotsLobeDoesNotHideItsMapsTexels) {
  // A spot of c / D0 9750 over a floor: its map, judged saturated over the
  // floor, was made 32 texels a side, and the lobe showed them at the
  // cone's edge (multi p99.9 191).
  render::Scene scene;
  expectWithinBounds(1000510, score(1000510, scene));
}

TEST_F(CorpusRootCauses, WorldOffsetsKeepTheirPrecision) {
  // Rooms 2200 to 8100 from the world's origin, in single floats 0.25 to
  // 1 mm apart: a spot's cone edge fell on the other side of pixel centres
  // (1000305: max 42; 1000685: 16), and millimetre heights lost their
  // fraction under every method (1000552: p99.9 5, 1000838: 6). The GPU is
  // now given positions relative to the eye.
  for (std::uint64_t seed : {1000305, 1000685, 1000552, 1000838}) {
    render::Scene scene;
    expectWithinBounds(seed, score(seed, scene));
  }
}

TEST_F(CorpusRootCauses, ASpotNoCookieDrawsIsLitPerPixelNotMerged) {
  // A spot of c / D0 110 over a box's top, too sharp for its cookie (so
  // multi drew it per pixel) and for the top's merge texels: merged because
  // its merge was no worse than the cookie would have been, auto p99.9 4,
  // max 22, where per pixel is exact.
  render::Scene scene;
  expectWithinBounds(1000474, score(1000474, scene));
}

TEST_F(CorpusRootCauses, ASpotItsCookieMissesIsLitPerPixel) {
  // A static spot of exponent 128 in a 76-degree cone over a floor, which
  // its cookie misses by up to 169 levels and the floor's merge texels by
  // 122. multi drew it from the cookie (seed 2000274: p99.9 162, max 172;
  // 2000084: 8, 19); auto merged it, because its cookie would miss as
  // much, beside tiles whose lights all went per pixel and whose estimates
  // left the merge out (2000084: estimated 1, measured 8 and 22; 2000274:
  // 5 and 12). Now every light-map method lights it per pixel where its
  // cookie misses more than a map may, auto merges no such spot, and a
  // tile beside a merge counts the merge's misses.
  for (std::uint64_t seed : {2000084u, 2000274u}) {
    render::Scene scene;
    expectWithinBounds(seed, score(seed, scene));
  }
}

TEST_F(CorpusRootCauses, ASpotsFlankItsCookieMissesIsLitPerPixel) {
  // Spots of high exponents whose axes miss a surface their lobes' flanks
  // cross, drawn from their cookies by multi at p99.9 16, 19 and 9 (max
  // 16, 25, 20): a lobe bends by up to 0.45 of its axis' bend there.
  corpus::CorpusDesc cd;
  cd.root = LUCENT_SOURCE_DIR;
  for (std::uint64_t seed : {1000477u, 1000657u, 1000674u}) {
    if (sharedDataMissing(corpus::generateScene(seed, cd))) {  // 1000657 holds the Duck
      std::printf("seed %llu skipped: ../shared/data is missing\n", static_cast<unsigned long long>(seed));
      continue;
    }
    render::Scene scene;
    expectWithinBounds(seed, score(seed, scene));
  }
}

TEST_F(CorpusRootCauses, AutoDrawsCurvedPiecesPerPixelWhereTheirTablesSumPastTheTarget) {
  // 43 lights over a glTF piece, each light's radial table within the
  // target, their sum not: auto drew it radial at p99.9 10.
  const std::uint64_t seed = 1000902;
  corpus::CorpusDesc cd;
  cd.root = LUCENT_SOURCE_DIR;
  if (sharedDataMissing(corpus::generateScene(seed, cd))) GTEST_SKIP() << "../shared/data is missing";
  render::Scene scene;
  const corpus::SceneScore sc = score(seed, scene);
  expectWithinBounds(seed, sc);
  auto r = render::Renderer::create(display(), scene, test::sized(320, 192));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE((*r)->render(Method::automatic, 0).ok());
  const render::Plan& plan = *(*r)->lastPlan();
  // Past the target a curved piece's lights are per pixel (the estimate
  // may stay past it: the tails cut past the lights' reach remain).
  int per_pixel = 0;
  for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
    if (!scene.surfaces[i].mesh || scene.surfaces[i].planar) continue;
    const render::SurfacePlan& sp = plan.surfaces[i];
    if (sp.estimated_error <= 3) continue;
    ++per_pixel;
    for (int p = sp.first_pass; p < sp.first_pass + sp.pass_count; ++p)
      EXPECT_EQ(plan.passes[p].kind, render::PassKind::pixel) << "surface " << i << " pass " << p;
  }
  EXPECT_GE(per_pixel, 1);
}

}  // namespace
