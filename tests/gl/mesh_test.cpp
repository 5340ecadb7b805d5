// Meshes on the GPU: Draco and glTF files lit by `reference` against the CPU
// evaluator, the Draco and plain boxes alike, every method on the glTF room
// against the reference, GLES2's texture rules, and bad assets through the
// command line (exit 3, one line, nothing written).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <tuple>

#include <gtest/gtest.h>

#include "assets/gltf_file.hpp"
#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "lighting/image_metrics.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/method_compare.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"
#include "support/scenes.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using test::sourcePath;

// A scene file in the test's temporary folder that names `surfaces`.
std::string writeScene(const std::string& dir, const std::string& surfaces, const std::string& extra = "") {
  const std::string path = dir + "/scene.json";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, R"({"version": 1, "camera": {"position": [2.2, 2.0, 3.0], "target": [0, 0.4, 0]},
    "ambient": [0.08, 0.08, 0.08], %s
    "lights": [{"type": "point", "position": [1.5, 2.5, 2], "attenuation": [0.5, 0, 0.15]},
               {"type": "spot", "position": [-1.5, 2.5, 1], "direction": [0.5, -1, -0.3], "cutoff_deg": 40,
                "exponent": 4, "color": [0.6, 0.7, 1], "attenuation": [1, 0, 0.05]}],
    "surfaces": [%s]})",
               extra.c_str(), surfaces.c_str());
  std::fclose(f);
  return path;
}

std::string shared(const std::string& f) { return sourcePath("../shared/data/draco/" + f); }

class Meshes : public test::MethodTest {
 protected:
  Scene loadFile(const std::string& path) {
    auto s = assets::loadScene(path);
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s.ok() ? s.value() : Scene{};
  }
  test::PixelDiff againstEvaluator(const Scene& scene, int w, int h, int stride) {
    auto r = Renderer::create(display(), scene, test::sized(w, h));
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r.ok()) return {};
    EXPECT_TRUE((*r)->render(Method::reference, 0).ok());
    return test::compareWithEvaluator(scene, (*r)->readback(), 0, stride);
  }
  void expectTwoMeshesAgreeWithTheEvaluator(const std::string& first, const std::string& second, const char* label);
};

// Two meshes beside each other on a floor, the reference against the CPU
// evaluator. Interpolated normals travel in a mediump varying (llvmpipe:
// fp32) and the evaluator interpolates in double: a level, as for the quads.
void Meshes::expectTwoMeshesAgreeWithTheEvaluator(const std::string& first, const std::string& second,
                                                   const char* label) {
  const Scene scene = loadFile(writeScene(test::tempDir(),
      first + "," + second + R"(, {"quad": {"origin": [-3, 0, 3], "u": [6, 0, 0], "v": [0, 0, -6]}})"));
  ASSERT_GE(scene.surfaces.size(), 3u);
  const test::PixelDiff d = againstEvaluator(scene, 400, 240, 3);
  std::printf("reference %s vs evaluator: %zu pixels, max %d, p99.9 %d, >1: %zu\n", label, d.compared, d.max,
              d.p999, d.over(1));
  EXPECT_GE(d.compared, 2000u);
  EXPECT_LE(d.p999, 1) << d.worst;
  EXPECT_LE(d.max, 2) << d.worst;
  EXPECT_EQ(d.background_wrong, 0u);
}

TEST_F(Meshes, DracoBunnyAndTexturedDuckAgreeWithTheEvaluator) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;
  // The bunny (curved, one surface), and the Duck (textured through its own
  // uv, REPEAT) beside it.
  expectTwoMeshesAgreeWithTheEvaluator(
      "{\"mesh\": \"" + shared("bunny_gltf.drc") + "\", \"transform\": {\"translate\": [-0.6, 0, 0], \"scale\": 6}}",
      "{\"gltf\": \"" + shared("Duck.glb") + "\", \"transform\": {\"translate\": [0.7, 0, 0], \"scale\": 0.6}}",
      "bunny and Duck");
}

// The same on every clone: the repository's own Draco sphere (edgebreaker)
// and torus (tools/make_draco_meshes.py, Debian's draco_encoder), curved
// surfaces with their own normals.
TEST_F(Meshes, OwnDracoMeshesAgreeWithTheEvaluator) {
  const std::string own = sourcePath("tests/data/draco/own/");
  expectTwoMeshesAgreeWithTheEvaluator(
      "{\"mesh\": \"" + own + "sphere.edgebreaker.cl10.drc\", \"transform\": {\"translate\": [-0.6, 0.5, 0], \"scale\": 0.5}}",
      "{\"mesh\": \"" + own + "torus.cl7.drc\", \"transform\": {\"translate\": [0.8, 0.2, 0], \"scale\": 0.5}}",
      "own sphere and torus");
}

TEST_F(Meshes, DracoAndPlainBoxesRenderAlike) {
  if (!lucent::test::haveSharedData()) GTEST_SKIP() << lucent::test::kNoSharedData;

  const std::string dir = test::tempDir();
  const Scene plain = loadFile(writeScene(dir, "{\"gltf\": \"" + shared("Box.glb") + "\"}"));
  const std::string dir2 = test::tempDir();
  const Scene packed = loadFile(writeScene(dir2, "{\"gltf\": \"" + shared("Box_Draco.glb") + "\"}"));
  for (Method m : {Method::reference, Method::automatic}) {
    auto a = Renderer::create(display(), plain, test::sized(400, 240));
    auto b = Renderer::create(display(), packed, test::sized(400, 240));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_TRUE((*a)->render(m, 0).ok());
    const Image ia = (*a)->readback();
    ASSERT_TRUE((*b)->render(m, 0).ok());
    const Image ib = (*b)->readback();
    const ImageError e = compareImages(ib, ia, {});
    std::printf("Box_Draco vs Box (%s): max %d, p99.9 %d\n", methodName(m), e.max, e.p999);
    // 14-bit positions move a vertex by 1/16383 of the box, far below a
    // pixel here: the silhouettes and the lighting match.
    EXPECT_LE(e.max, 1);
  }
}

TEST_F(Meshes, EveryMethodOnTheGltfRoom) {
  const Scene room = load("assets/scenes/gltf_room.json");
  ASSERT_EQ(room.lights.size(), 3u);
  for (Method m : {Method::automatic, Method::multi, Method::merged, Method::accumulate, Method::modulate,
                   Method::vertex, Method::unlit}) {
    const test::MethodRun r = run(room, m);
    test::printRun(methodName(m), r);
    // The planar pieces get light maps (or merges) exactly as quads do; the
    // sphere (curved) and the spot are drawn per pixel.
    // accumulate's 8-bit sums (no half-float light buffer) cap irradiance at
    // 2 (k >= 1/2), which the red sphere under the spot passes: 14 levels on
    // G and B there, a limit the stability table records; bounded here only
    // with the light buffer.
    const bool capped = m == Method::accumulate && !display().caps().half_float_target;
    if ((m == Method::automatic || m == Method::multi || m == Method::accumulate) && !capped) {
      EXPECT_LE(r.err.p999, 3 + test::referenceRoundingP999(r)) << methodName(m);
    }
    if (m == Method::multi || m == Method::accumulate) {
      EXPECT_GT(r.light_maps, 0) << methodName(m);
    }
  }
  // `merged` bakes the spot too, and a texel grid blurs its cone's edge (the
  // demo's spot shows the same, max 31): held to the bound without the spot.
  Scene points = room;
  for (std::size_t l = 0; l < points.lights.size(); ++l)
    if (points.lights[l].type == LightType::spot) points.lights.erase(points.lights.begin() + std::ptrdiff_t(l--));
  ASSERT_EQ(points.lights.size(), 2u);
  const test::MethodRun merged = run(points, Method::merged);
  test::printRun("merged, point lights", merged);
  EXPECT_LE(merged.err.p999, 3);
}

TEST_F(Meshes, CurvedPiecesTakeRadialOrVolumePasses) {
  // The sphere (curved) under the room's point light and spot: radial
  // tables without OES_texture_3D, volumes where their estimated error is
  // within the target, per pixel only without either (shapes off).
  const Scene room = load("assets/scenes/gltf_room.json");
  for (const auto& [volumes, shapes, want] :
       {std::tuple{false, true, PassKind::radial}, std::tuple{true, true, PassKind::volume},
        std::tuple{false, false, PassKind::pixel}}) {
    PlanDesc d;
    d.method = Method::automatic;
    d.volumes = volumes;
    d.shapes = shapes;
    d.costs = test::freeTables();  // llvmpipe's own profile draws the sphere per pixel
    Planner planner(room, d);
    const Plan& plan = planner.update(0);
    int curved = 0;
    for (std::size_t s = 0; s < room.surfaces.size(); ++s) {
      if (room.surfaces[s].planar) continue;
      ++curved;
      const SurfacePlan& sp = plan.surfaces[s];
      ASSERT_GE(sp.pass_count, 1);
      for (int p = 0; p < sp.pass_count; ++p) {
        const PlannedPass& pass = plan.passes[std::size_t(sp.first_pass + p)];
        // The spot's pass carries it first, with its cookie.
        if (want != PassKind::pixel && volumes) {
          EXPECT_TRUE(pass.kind == PassKind::volume || pass.kind == PassKind::radial) << passKindName(pass.kind);
        } else {
          EXPECT_EQ(pass.kind, want) << passKindName(pass.kind);
        }
        if (want != PassKind::pixel) {
          EXPECT_EQ(pass.spots, 1);
        }
      }
    }
    EXPECT_EQ(curved, 1);
  }
}

TEST_F(Meshes, NonPowerOfTwoClampTextureSamplesAsTheEvaluatorSays) {
  // npot_clamp.gltf keeps its 3 x 5 texture with CLAMP_TO_EDGE (GLES2 core
  // allows no other NPOT use); npot_repeat.gltf was resampled to 4 x 8. Both
  // must look as the CPU evaluator samples them (the quad is 0..1 in x, y).
  for (const char* f : {"npot_clamp.gltf", "npot_repeat.gltf"}) {
    const std::string dir = test::tempDir();
    const std::string path = dir + "/scene.json";
    std::FILE* out = std::fopen(path.c_str(), "w");
    std::fprintf(out, R"({"version": 1, "camera": {"position": [0.5, 0.5, 1.6], "target": [0.5, 0.5, 0]},
      "ambient": [1, 1, 1], "surfaces": [{"gltf": "%s"}]})",
                 sourcePath(std::string("tests/data/gltf/") + f).c_str());
    std::fclose(out);
    const Scene scene = loadFile(path);
    const test::PixelDiff d = againstEvaluator(scene, 240, 240, 1);
    std::printf("%s vs evaluator: %zu pixels, max %d, p99.9 %d\n", f, d.compared, d.max, d.p999);
    EXPECT_GE(d.compared, 10000u);
    EXPECT_LE(d.max, 1) << f << " " << d.worst;
  }
}

TEST_F(Meshes, TexturesPastTheSizeLimitAreDownscaledWithAWarning) {
  const Scene room = load("assets/scenes/gltf_room.json");
  RendererDesc desc = test::sized(200, 120);
  desc.max_texture_size = 64;  // the floor's tiles are 128 x 128
  auto r = Renderer::create(display(), room, desc);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ((*r)->warnings().size(), 1u);
  EXPECT_NE((*r)->warnings()[0].find("MAX_TEXTURE_SIZE 64"), std::string::npos) << (*r)->warnings()[0];
  EXPECT_TRUE((*r)->render(Method::reference, 0).ok());
}

// --- the command line ---------------------------------------------------

struct BadAsset {
  const char* surface;  // the scene's surfaces entry
  const char* says;
};

class CliBadAssets : public ::testing::TestWithParam<BadAsset> {};

TEST_P(CliBadAssets, ExitThreeOneLineAndNoOutput) {
  const std::string dir = test::tempDir();
  std::string surface = GetParam().surface;
  if (surface.find("@shared/") != std::string::npos && !test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;
  for (const char* key : {"@shared/", "@data/"}) {
    const std::string with = std::string(key) == "@shared/" ? shared("") : sourcePath("tests/data/");
    for (std::size_t at; (at = surface.find(key)) != std::string::npos;) surface.replace(at, std::strlen(key), with);
  }
  const std::string scene = writeScene(dir, surface);
  const std::string out = dir + "/out.png";
  const auto r = test::runLucent({"render", scene, "-o", out, "--stats", dir + "/s.json"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  // One line (warnings before it are allowed: they say what was skipped).
  std::string last = r.err;
  while (!last.empty() && last.back() == '\n') last.pop_back();
  last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
  EXPECT_EQ(last.rfind("lucent: " + scene + ": surfaces[0]", 0), 0u) << r.err;
  EXPECT_NE(last.find(GetParam().says), std::string::npos) << r.err;
  EXPECT_FALSE(test::fileExists(out));
  EXPECT_FALSE(test::fileExists(dir + "/s.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, CliBadAssets,
    ::testing::Values(BadAsset{R"({"mesh": "@data/draco/own/sphere_points.drc"})", "point cloud"},
                      BadAsset{R"({"mesh": "@data/gltf/random.glb"})", "not Draco data"},
                      BadAsset{R"({"gltf": "@data/gltf/random.glb"})", "random.glb"},
                      BadAsset{R"({"gltf": "@data/gltf/truncated.glb"})", "truncated.glb"},
                      BadAsset{R"({"mesh": "@data/draco/huge_count.drc"})", "huge_count.drc"},
                      BadAsset{R"({"mesh": "@data/draco/nan.drc"})", "not a finite number"},
                      BadAsset{R"({"gltf": "@data/gltf/nan_position.gltf"})", "not a finite number"},
                      BadAsset{R"({"gltf": "@data/gltf/bad_accessor_range.gltf"})", "run past the end"},
                      BadAsset{R"({"gltf": "@data/gltf/bad_view_past_buffer.gltf"})", "past the end of buffer"},
                      BadAsset{R"({"gltf": "@data/gltf/missing_bin.gltf"})", "missing.bin"},
                      BadAsset{R"({"gltf": "@data/gltf/missing_image.gltf"})", "missing.png"},
                      BadAsset{R"({"gltf": "@data/gltf/skinned.gltf"})", "skin"},
                      BadAsset{R"({"gltf": "@data/gltf/morph.gltf"})", "morph"},
                      BadAsset{R"({"gltf": "@data/gltf/required_ext.gltf"})", "KHR_materials_made_up"},
                      BadAsset{R"({"gltf": "@data/gltf/bad_draco.glb"})", "Draco"}),
    [](const auto& info) {
      // The file name, as the test's name: cube_pc_drc, random_glb_as_mesh, ...
      std::string f = info.param.surface;
      f = f.substr(f.rfind('/') + 1);
      f = f.substr(0, f.find('"'));
      if (std::string(info.param.surface).find("\"mesh\"") != std::string::npos) f += "_as_mesh";
      return test::testName(f);
    });

TEST(CliMeshes, TheGltfRoomRendersAndCountsItsSurfaces) {
  const std::string dir = test::tempDir();
  const auto r = test::runLucent({"render", sourcePath("assets/scenes/gltf_room.json"), "-o", dir + "/room.png",
                                  "--stats", dir + "/s.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string stats = test::readFile(dir + "/s.json");
  EXPECT_NE(stats.find("\"planar\": 9"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"curved\": 1"), std::string::npos) << stats;
  // The sample loads without a warning (a light's range would be one).
  EXPECT_EQ(r.err.find("warning: "), std::string::npos) << r.err;
  const auto p = test::runLucent({"plan", sourcePath("assets/scenes/gltf_room.json")});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("\"kind\": \"curved\""), std::string::npos);
  EXPECT_NE(p.out.find("\"curved_surfaces\": 1"), std::string::npos);
}

}  // namespace

namespace {

// docs/assets.md's workflow: a glTF export compressed with Debian's
// draco_transcoder (11-bit positions by default) renders as the original.
TEST(CliMeshes, DracoTranscoderOutputRendersAsTheOriginal) {
  const char* tool = "/usr/bin/draco_transcoder";
  if (!test::fileExists(tool)) GTEST_SKIP() << "draco_transcoder missing (Debian package draco, tools/deps.sh)";
  const std::string dir = test::tempDir();
  const std::string glb = dir + "/room_draco.glb";
  const std::string cmd = std::string(tool) + " -i '" + sourcePath("assets/meshes/room.glb") + "' -o '" + glb + "' > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::string scene = test::readFile(sourcePath("assets/scenes/gltf_room.json"));
  scene.replace(scene.find("../meshes/room.glb"), std::strlen("../meshes/room.glb"), glb);
  const std::string scene_path = dir + "/scene.json";
  test::writeFile(scene_path, scene);
  const auto a = test::runLucent({"render", sourcePath("assets/scenes/gltf_room.json"), "-o", dir + "/a.png"});
  const auto b = test::runLucent({"render", scene_path, "-o", dir + "/b.png", "--stats", dir + "/s.json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(test::readFile(dir + "/s.json").find("\"planar\": 9"), std::string::npos);  // faces still found
  auto ia = assets::readPng(dir + "/a.png");
  auto ib = assets::readPng(dir + "/b.png");
  ASSERT_TRUE(ia.ok() && ib.ok());
  const ImageError e = compareImages(ib.value(), ia.value(), {});
  std::size_t over2 = 0;
  for (std::size_t i = 0; i < ia->rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(ia->rgba[i + c]) - int(ib->rgba[i + c])));
    over2 += worst > 2;
  }
  std::printf("transcoded room vs original: max %d, p99.9 %d, %zu pixels > 2\n", e.max, e.p999, over2);
  // 11-bit positions move a vertex of the 10 m room by up to 2.4 mm: some
  // silhouette pixels change owner (measured 60 of 384,000); the light does not.
  EXPECT_LE(e.p999, 2);
  EXPECT_LE(over2, ia->rgba.size() / 4 / 1000);
}

}  // namespace
