// `lucent render` and `lucent info` end to end, through Mesa's EGL.
#include <cstdlib>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "support/gl_fixture.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;
using namespace lucent::test;

const std::string kDemo = sourcePath("assets/scenes/demo.json");

// Whether this run's driver (after LUCENT_DISABLE_EXTENSIONS) has `name`.
bool driverHas(const char* name) {
  auto d = Display::create();
  // The driver stays mapped past exit, so LeakSanitizer can match its
  // suppressions (unpinned, libc 2.36-9+deb12u15 showed its frames as
  // "<unknown module>").
  lucent::test::pinLoadedLibraries();
  return d.ok() && (*d)->caps().hasExtension(name);
}

TEST(CliRender, WritesTheLastFrameAndStats) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/demo.png", "--frames", "5", "--size", "400x240",
                      "--method", "reference", "--stats", dir + "/stats.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto img = assets::readPng(dir + "/demo.png");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->width, 400);
  EXPECT_EQ(img->height, 240);
  // -o holds frame 4, the last: the orbiting light has moved since frame 0.
  auto scene = assets::loadScene(kDemo);
  ASSERT_TRUE(scene.ok());
  const PixelDiff last = compareWithEvaluator(*scene, *img, 4, 2);
  EXPECT_GT(last.compared, 10000u);
  EXPECT_LE(last.max, 1) << last.worst;

  const auto j = nlohmann::json::parse(readFile(dir + "/stats.json"));
  for (const char* key : {"method", "width", "height", "frames", "frame_ms", "passes", "draw_calls",
                          "program_changes", "texture_binds", "fragments_shaded", "texture_bytes",
                          "light_map_bytes", "buffer_bytes", "gl_renderer"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "reference");
  EXPECT_EQ(j["rendered_method"], "reference");
  EXPECT_EQ(j["width"], 400);
  EXPECT_EQ(j["frames"], 5);
  EXPECT_EQ(j["timed_frames"], 4);
  EXPECT_EQ(j["passes"], 4);
  EXPECT_EQ(j["draw_calls"], 4);
  EXPECT_GT(j["fragments_shaded"].get<int>(), 400 * 240 / 2);
  EXPECT_LE(j["fragments_shaded"].get<int>(), 400 * 240);  // no overdraw in this view
  EXPECT_EQ(j["texture_bytes"], 128 * 128 * 4 + 4);
  EXPECT_EQ(j["light_map_bytes"], 0);
  // The scene's vertex buffers: each surface's vertices (a quad's 6 or a
  // mesh piece's own) and its quad's 6, 10 floats each.
  std::size_t vertices = 0;
  for (const render::Surface& s : scene->surfaces) vertices += (s.mesh ? s.mesh->vertices.size() : 6) + 6;
  EXPECT_EQ(j["buffer_bytes"], vertices * 10 * sizeof(float));
  EXPECT_GT(j["frame_ms"]["median"].get<double>(), 0);
  EXPECT_LE(j["frame_ms"]["min"].get<double>(), j["frame_ms"]["median"].get<double>());
  // The Gallium driver the run asked for (llvmpipe, or softpipe in tools/test.sh's rerun).
  const char* driver = std::getenv("GALLIUM_DRIVER");
  EXPECT_NE(j["gl_renderer"].get<std::string>().find(driver ? driver : "llvmpipe"), std::string::npos);
  EXPECT_EQ(j["target"], "fbo");
}

TEST(CliRender, UnlitAndPbuffer) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/u.png", "--method", "unlit", "--size", "64x48",
                      "--stats", dir + "/s.json"},
                     {{"LUCENT_FORCE_PBUFFER", "1"}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(readFile(dir + "/s.json"));
  EXPECT_EQ(j["rendered_method"], "unlit");
  EXPECT_EQ(j["target"], "pbuffer");
}

TEST(CliRender, MissingPlatformIsExitFourAndWritesNothing) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/o.png"},
                     {{"LUCENT_DISABLE_EXTENSIONS", "EGL_MESA_platform_surfaceless"}});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("surfaceless"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_FALSE(fileExists(dir + "/o.png"));
  auto i = runLucent({"info"}, {{"LUCENT_DISABLE_EXTENSIONS", "EGL_MESA_platform_surfaceless"}});
  EXPECT_EQ(i.exit_code, 4);
}

TEST(CliRender, SizeBeyondTheDeviceIsExitFour) {
  const std::string dir = tempDir();
  auto r = runLucent({"render", kDemo, "-o", dir + "/o.png", "--size", "99999x8"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_FALSE(fileExists(dir + "/o.png"));
}

TEST(CliRender, UnwritableOutputIsUsage) {
  auto r = runLucent({"render", kDemo, "-o", "/nonexistent-dir/o.png", "--size", "32x32"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent-dir/o.png"), std::string::npos);
}

TEST(CliInfo, PrintsRendererAndLimits) {
  auto r = runLucent({"info"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"GL_RENDERER: ", "GL_VERSION: OpenGL ES 2.0", "GL_MAX_TEXTURE_SIZE",
                        "GL_MAX_VARYING_VECTORS", "GL_MAX_FRAGMENT_UNIFORM_VECTORS", "fragment highp: yes",
                        "EGL platform: surfaceless", "extensions ("})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace

namespace {

TEST(CliRender, WithoutFragmentHighpTheReferenceSaysSo) {
  const std::string dir = lucent::test::tempDir();
  auto r = lucent::test::runLucent({"render", kDemo, "-o", dir + "/o.png", "--size", "200x120", "--method",
                                    "reference", "--stats", dir + "/s.json"},
                                   {{"LUCENT_DISABLE_FRAGMENT_HIGHP", "1"}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no fragment highp"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(lucent::test::readFile(dir + "/s.json"));
  EXPECT_EQ(j["fragment_highp"], false);
  EXPECT_EQ(j["precision"], "mediump (reduced accuracy)");
}

}  // namespace

namespace {

TEST(CliRender, LightMapMethodsReportMapsAndPasses) {
  const std::string dir = lucent::test::tempDir();
  const std::string scene = lucent::test::sourcePath("tests/scenes/lm_room_32.json");
  for (const char* m : {"modulate", "accumulate", "vertex"}) {
    auto r = lucent::test::runLucent({"render", scene, "-o", dir + "/o.png", "--size", "200x120", "--method", m,
                                      "--frames", "2", "--stats", dir + "/s.json"});
    ASSERT_EQ(r.exit_code, 0) << m << ": " << r.err;
    const auto j = nlohmann::json::parse(lucent::test::readFile(dir + "/s.json"));
    EXPECT_EQ(j["rendered_method"], m);
    // f16 where OES_texture_half_float_linear is (llvmpipe), l8 under the
    // tools/test.sh rerun that hides it.
    const bool f16 = driverHas("GL_OES_texture_half_float_linear");
    EXPECT_GT(j["passes"].get<int>(), std::string(m) == "vertex" ? 3 : 32) << m;
    EXPECT_EQ(j["fallback_passes"], 0) << m;
    if (std::string(m) == "vertex") {
      EXPECT_EQ(j["light_map_bytes"], 0);
    } else {
      // One mix (inverse-square), a map per extent class its uses need (the
      // floor's and the walls'), each of the default size (128^2 f16 or
      // 256^2 l8) or a half or a quarter of it per side.
      const int maps = j["light_maps"];
      const int full = f16 ? 128 * 128 * 2 : 256 * 256;
      EXPECT_GE(maps, 1) << m;
      EXPECT_LE(maps, 3) << m;
      EXPECT_LE(j["light_map_bytes"].get<int>(), maps * full) << m;
      EXPECT_GE(j["light_map_bytes"].get<int>(), maps * full / 16) << m;
      EXPECT_EQ(j["map_format"], f16 ? "f16" : "l8");
    }
  }
  auto small = lucent::test::runLucent({"render", scene, "-o", dir + "/o.png", "--size", "64x48", "--method",
                                        "accumulate", "--map-format", "l8", "--stats", dir + "/s.json"});
  ASSERT_EQ(small.exit_code, 0) << small.err;
  const auto j = nlohmann::json::parse(lucent::test::readFile(dir + "/s.json"));
  EXPECT_EQ(j["map_size"], 256);  // the l8 default
  EXPECT_EQ(j["map_format"], "l8");
  EXPECT_LE(j["light_map_bytes"].get<int>(), j["light_maps"].get<int>() * 256 * 256);
  EXPECT_GE(j["light_map_bytes"].get<int>(), j["light_maps"].get<int>() * 64 * 64);
  // Without half-float textures auto falls back to l8.
  auto fallback = lucent::test::runLucent(
      {"render", scene, "-o", dir + "/o.png", "--size", "64x48", "--method", "modulate", "--map-size", "64",
       "--stats", dir + "/s.json"},
      {{"LUCENT_DISABLE_EXTENSIONS", "GL_OES_texture_half_float_linear"}});
  ASSERT_EQ(fallback.exit_code, 0) << fallback.err;
  const auto k = nlohmann::json::parse(lucent::test::readFile(dir + "/s.json"));
  EXPECT_EQ(k["map_format"], "l8");
  EXPECT_LE(k["light_map_bytes"].get<int>(), k["light_maps"].get<int>() * 64 * 64);
  EXPECT_GE(k["light_map_bytes"].get<int>(), k["light_maps"].get<int>() * 16 * 16);
  EXPECT_EQ(lucent::test::runLucent({"render", scene, "-o", dir + "/o.png", "--map-size", "48"}).exit_code, 2);
  EXPECT_EQ(lucent::test::runLucent({"render", scene, "-o", dir + "/o.png", "--map-format", "rgb"}).exit_code, 2);
}

}  // namespace
