// The scene parser: valid files load, and every bad input is one clear line
// "FILE: JSON.PATH: problem" with ErrorKind::input (exit 3).
#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "support/run_command.hpp"

namespace {

using lucent::ErrorKind;
using lucent::assets::loadScene;
using lucent::assets::parseScene;
using lucent::test::sourcePath;

constexpr const char* kQuad = R"({"quad": {"origin": [0,0,0], "u": [1,0,0], "v": [0,0,-1]}})";

std::string sceneWith(const std::string& extra, const std::string& surfaces = kQuad) {
  return std::string(R"({"version": 1, )") + extra + (extra.empty() ? "" : ", ") +
         R"("surfaces": [)" + surfaces + "]}";
}

TEST(SceneFile, DemoLoads) {
  auto s = loadScene(sourcePath("assets/scenes/demo.json"));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->lights.size(), 3u);
  EXPECT_EQ(s->surfaces.size(), 4u);
  EXPECT_EQ(s->materials.size(), 4u);  // default + 3
  ASSERT_NE(s->materials[s->surfaces[0].material].texture, nullptr);
  EXPECT_EQ(s->materials[s->surfaces[0].material].texture->width, 128);
  EXPECT_TRUE(s->lights[1].orbit.enabled);
  EXPECT_EQ(s->lights[2].type, lucent::render::LightType::spot);
  EXPECT_NEAR(glm::length(s->lights[2].direction), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s->camera.fov_y_deg, 55);
}

TEST(SceneFile, DefaultsAndFullLight) {
  auto s = parseScene(sceneWith(R"("lights": [{"type": "point", "position": [0, 1, 0]}])"), "x.json");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto& l = s->lights[0];
  EXPECT_EQ(l.color, glm::dvec3(1));
  EXPECT_EQ(l.attenuation, glm::dvec3(1, 0, 0));  // OpenGL's default
  EXPECT_FALSE(l.is_static);
  EXPECT_EQ(s->camera.position, glm::dvec3(0, 6, 6));
  EXPECT_EQ(s->ambient, glm::dvec3(0));
  EXPECT_EQ(s->surfaces[0].material, 0);
  EXPECT_EQ(s->surfaces[0].uv_scale, glm::dvec2(1, 1));
}

TEST(SceneFile, EmptySceneIsValid) {
  auto s = parseScene(R"({"version": 1})", "empty.json");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(s->surfaces.empty());
  EXPECT_TRUE(s->lights.empty());
}

struct BadCase {
  const char* name;
  std::string text;
  std::string message;  // the whole expected line
};

class SceneFileBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneFileBad, RefusedWithOneLine) {
  const BadCase& c = GetParam();
  auto s = parseScene(c.text, "scene.json");
  ASSERT_FALSE(s.ok()) << c.name;
  EXPECT_EQ(s.error().kind, ErrorKind::input);
  EXPECT_EQ(s.error().message, c.message);
  EXPECT_EQ(s.error().message.find('\n'), std::string::npos);
}

const std::string kLight = R"("type": "point", "position": [0, 1, 0])";

INSTANTIATE_TEST_SUITE_P(
    AllCases, SceneFileBad,
    ::testing::Values(
        BadCase{"not_object", "[1, 2]", "scene.json: (top level): expected an object, got an array"},
        BadCase{"no_version", R"({"surfaces": []})", "scene.json: version: is required"},
        BadCase{"bad_version", R"({"version": 2})",
                "scene.json: version: expected 1 (the only scene version this build reads)"},
        BadCase{"unknown_top", R"({"version": 1, "lihgts": []})", "scene.json: lihgts: unknown key"},
        BadCase{"unknown_nested", sceneWith(R"("lights": [{)" + kLight + R"(, "colour": [1,1,1]}])"),
                "scene.json: lights[0].colour: unknown key"},
        BadCase{"wrong_type", sceneWith(R"("ambient": "dim")"), "scene.json: ambient: expected 3 numbers"},
        BadCase{"wrong_length",
                sceneWith(R"("lights": [{)" + kLight + R"(}, {)" + kLight + R"(}, {)" + kLight +
                          R"(, "attenuation": [1, 0]}])"),
                "scene.json: lights[2].attenuation: expected 3 numbers"},
        BadCase{"string_in_vector", sceneWith(R"("ambient": [0, "a", 0])"),
                "scene.json: ambient: expected 3 numbers"},
        BadCase{"infinite", sceneWith(R"("ambient": [0, 1e999, 0])"),
                "scene.json: number overflow parsing '1e999'"},
        BadCase{"all_zero_attenuation",
                sceneWith(R"("lights": [{)" + kLight + R"(, "attenuation": [0, 0, 0]}])"),
                "scene.json: lights[0].attenuation: kc, kl and kq are all 0 (infinite light)"},
        BadCase{"negative_attenuation",
                sceneWith(R"("lights": [{)" + kLight + R"(, "attenuation": [1, -0.5, 0]}])"),
                "scene.json: lights[0].attenuation: expected numbers >= 0"},
        BadCase{"negative_color", sceneWith(R"("lights": [{)" + kLight + R"(, "color": [1, -1, 0]}])"),
                "scene.json: lights[0].color: expected numbers >= 0"},
        BadCase{"degenerate_quad",
                sceneWith("", R"({"quad": {"origin": [0,0,0], "u": [1,0,0], "v": [2,0,0]}})"),
                "scene.json: surfaces[0].quad: degenerate quad (u and v must be non-zero and not parallel)"},
        BadCase{"zero_quad_edge",
                sceneWith("", R"({"quad": {"origin": [0,0,0], "u": [0,0,0], "v": [0,1,0]}})"),
                "scene.json: surfaces[0].quad: degenerate quad (u and v must be non-zero and not parallel)"},
        BadCase{"zero_fov", sceneWith(R"("camera": {"fov_y_deg": 0})"),
                "scene.json: camera.fov_y_deg: expected degrees in (0, 180)"},
        BadCase{"eye_is_target", sceneWith(R"("camera": {"position": [1,2,3], "target": [1,2,3]})"),
                "scene.json: camera.target: equals the camera position"},
        BadCase{"up_parallel", sceneWith(R"("camera": {"position": [0,5,0], "target": [0,0,0]})"),
                "scene.json: camera.up: is parallel to the view direction"},
        BadCase{"far_before_near", sceneWith(R"("camera": {"near": 10, "far": 1})"),
                "scene.json: camera.far: expected a distance greater than near"},
        BadCase{"mesh_surface", sceneWith("", R"({"mesh": "meshes/bunny.drc"})"),
                "scene.json: surfaces[0].mesh: meshes/bunny.drc: cannot open: No such file or directory"},
        BadCase{"gltf_surface", sceneWith("", R"({"gltf": "room.glb"})"),
                "scene.json: surfaces[0].gltf: room.glb: cannot open: No such file or directory"},
        BadCase{"two_kinds", sceneWith("", R"({"gltf": "room.glb", "quad": {}})"),
                "scene.json: surfaces[0]: expected exactly one of \"quad\", \"mesh\" or \"gltf\""},
        BadCase{"unknown_material",
                sceneWith("", R"({"quad": {"origin": [0,0,0], "u": [1,0,0], "v": [0,1,0]}, "material": "gold"})"),
                "scene.json: surfaces[0].material: no material named \"gold\""},
        BadCase{"albedo_over_one", sceneWith(R"("materials": {"m": {"base_color": [1.5, 0, 0]}})"),
                "scene.json: materials.m.base_color: expected numbers in [0, 1]"},
        BadCase{"missing_texture", sceneWith(R"("materials": {"m": {"texture": "nope.png"}})"),
                "scene.json: materials.m.texture: nope.png: cannot open: No such file or directory"},
        BadCase{"bad_light_type", sceneWith(R"("lights": [{"type": "area", "position": [0,1,0]}])"),
                "scene.json: lights[0].type: expected \"point\" or \"spot\", got \"area\""},
        BadCase{"no_position", sceneWith(R"("lights": [{"type": "point"}])"),
                "scene.json: lights[0].position: is required (or an orbit)"},
        BadCase{"spot_key_on_point", sceneWith(R"("lights": [{)" + kLight + R"(, "cutoff_deg": 30}])"),
                "scene.json: lights[0].cutoff_deg: applies to spot lights only"},
        BadCase{"spot_without_direction",
                sceneWith(R"("lights": [{"type": "spot", "position": [0,1,0], "cutoff_deg": 30}])"),
                "scene.json: lights[0].direction: is required"},
        BadCase{"spot_cutoff_too_wide",
                sceneWith(R"("lights": [{"type": "spot", "position": [0,1,0], "direction": [0,-1,0], "cutoff_deg": 120}])"),
                "scene.json: lights[0].cutoff_deg: expected degrees in (0, 90]"},
        BadCase{"orbit_zero_period",
                sceneWith(R"("lights": [{"type": "point", "orbit": {"center": [0,1,0], "radius": 1, "period_frames": 0}}])"),
                "scene.json: lights[0].orbit.period_frames: expected a number of frames > 0"},
        BadCase{"static_not_bool", sceneWith(R"("lights": [{)" + kLight + R"(, "static": 1}])"),
                "scene.json: lights[0].static: expected true or false, got a number"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(SceneFile, MalformedJsonNamesLineAndColumn) {
  auto s = parseScene("{\"version\": 1,\n  \"lights\": [}", "scene.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::input);
  EXPECT_EQ(s.error().message.rfind("scene.json: line 2, column 14: malformed JSON: ", 0), 0u)
      << s.error().message;
}

TEST(SceneFile, NanIsNotJson) {
  // JSON has no NaN; the literal is a syntax error, reported as such.
  auto s = parseScene(R"({"version": 1, "ambient": [NaN, 0, 0]})", "scene.json");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("malformed JSON"), std::string::npos) << s.error().message;
}

TEST(SceneFile, MissingFile) {
  auto s = loadScene("/nonexistent/scene.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::input);
  EXPECT_EQ(s.error().message, "/nonexistent/scene.json: cannot open: No such file or directory");
}

TEST(SceneFile, TexturePathIsRelativeToTheSceneFile) {
  const std::string dir = lucent::test::tempDir();
  lucent::test::writeFile(dir + "/s.json",
                          R"({"version": 1, "materials": {"t": {"texture": ")" +
                              sourcePath("assets/textures/tiles.png") + R"("}}})");
  EXPECT_TRUE(loadScene(dir + "/s.json").ok());
  lucent::test::writeFile(dir + "/r.json", R"({"version": 1, "materials": {"t": {"texture": "t.png"}}})");
  auto r = loadScene(dir + "/r.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(dir + "/t.png"), std::string::npos) << r.error().message;
}

}  // namespace
