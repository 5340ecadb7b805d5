// The app-facing API (include/lucent/lucent.hpp): a View on lucent's own
// display and on the app's EGL context, lights switched, moved and
// recoloured against the reference of the scene so changed, errors as
// values. (The installed package is built against in display_test.cpp.)
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>

#include <gtest/gtest.h>

#include "lucent/lucent.hpp"

#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "lighting/image_metrics.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/run_command.hpp"

namespace lucent {
namespace {

constexpr const char* kScene = "tests/scenes/goal_room_static.json";

render::Image toImage(const std::vector<std::uint8_t>& rgba, int w, int h) {
  render::Image img(w, h);
  img.rgba = rgba;
  return img;
}

// The reference of `scene` (as edited) at 800x480 on a display of its own.
render::Image referenceOf(const render::Scene& scene) {
  auto d = Display::create();
  EXPECT_TRUE(d.ok());
  if (!d.ok()) return {};
  test::pinLoadedLibraries();
  auto r = render::Renderer::create(**d, scene, {});
  EXPECT_TRUE(r.ok());
  if (!r.ok()) return {};
  EXPECT_TRUE((*r)->render(render::Method::reference, 0).ok());
  return (*r)->readback();
}

render::Scene loadScene() {
  auto s = assets::loadScene(test::sourcePath(kScene));
  EXPECT_TRUE(s.ok());
  return s.ok() ? s.value() : render::Scene{};
}

// planned_test's bounds for auto on this scene, with its cross-architecture
// level (aarch64 under qemu measures p99.9 4 here, x86 2; docs/architecture.md,
// "Measuring").
const int kCrossArchLevels = std::string(LUCENT_EMULATOR).empty() ? 0 : 1;
void expectNearReference(const render::Image& got, const render::Image& want, const char* what) {
  const render::ImageError e = render::compareImages(got, want, {});
  std::printf("%s: p99.9 %d, max %d levels against reference\n", what, e.p999, e.max);
  EXPECT_LE(e.p999, 3 + kCrossArchLevels) << what;
  EXPECT_LE(e.max, 6) << what;
}

TEST(Api, ViewRendersTheSceneWithinTheReferenceBounds) {
  auto v = View::create(test::sourcePath(kScene));
  ASSERT_TRUE(v.ok()) << v.error().message;
  test::pinLoadedLibraries();
  EXPECT_EQ((*v)->width(), 800);
  EXPECT_EQ((*v)->lightCount(), 6);
  ASSERT_TRUE((*v)->render().ok());
  const FrameStats st = (*v)->stats();
  EXPECT_EQ(st.frame, 0);
  EXPECT_EQ(st.method, "auto");
  EXPECT_GT(st.passes, 0u);
  expectNearReference(toImage((*v)->readRgba(), 800, 480), referenceOf(loadScene()), "View auto");
}

TEST(Api, LightsSwitchMoveAndRecolourAsTheReferenceOfTheEditedScene) {
  auto v = View::create(test::sourcePath(kScene));
  ASSERT_TRUE(v.ok()) << v.error().message;
  test::pinLoadedLibraries();
  View& view = **v;
  render::Scene edited = loadScene();
  // Light 1 off: as the scene without it.
  ASSERT_TRUE(view.setLightOn(1, false).ok());
  ASSERT_TRUE(view.render(0).ok());
  const render::Image off = toImage(view.readRgba(), 800, 480);
  render::Scene without = edited;
  without.lights.erase(without.lights.begin() + 1);
  expectNearReference(off, referenceOf(without), "light 1 off");
  EXPECT_FALSE(view.light(1)->on);
  // Light 0 moved and recoloured, light 1 on again.
  ASSERT_TRUE(view.setLightOn(1, true).ok());
  ASSERT_TRUE(view.setLightPosition(0, {0.5, 2.5, -0.5}).ok());
  ASSERT_TRUE(view.setLightColor(0, {1.0, 0.4, 0.1}).ok());
  ASSERT_TRUE(view.render(0).ok());
  edited.lights[0].position = {0.5, 2.5, -0.5};
  edited.lights[0].orbit.enabled = false;
  edited.lights[0].color = {1.0, 0.4, 0.1};
  expectNearReference(toImage(view.readRgba(), 800, 480), referenceOf(edited), "light 0 moved, recoloured");
  const auto l0 = view.light(0);
  ASSERT_TRUE(l0.ok());
  EXPECT_EQ(l0->position[1], 2.5);
  EXPECT_EQ(l0->color[1], 0.4);
  // Every light off: the ambient term alone, as the reference of no lights.
  for (int i = 0; i < view.lightCount(); ++i) ASSERT_TRUE(view.setLightOn(i, false).ok());
  ASSERT_TRUE(view.render(0).ok());
  render::Scene dark = edited;
  dark.lights.clear();
  expectNearReference(toImage(view.readRgba(), 800, 480), referenceOf(dark), "every light off");
}

// A light dimmed in its file and brightened through the View reaches as far
// as the brighter light does: every method cuts a light where it falls below
// the negligible level, and that distance follows its colour. The light is 4
// above the floor, past the dim light's reach (3.2), well within the bright
// one's (32). Before the per-frame scene data (docs/architecture.md),
// modulate and accumulate computed the reach once, at creation: the floor
// stayed unlit, 26 and 25 levels from the bright file's image.
TEST(Api, ABrightenedLightReachesAsFarAsItsNewColour) {
  const std::string dir = test::tempDir();
  const auto write = [&](const std::string& name, double c) {
    const std::string rgb = std::to_string(c) + ", " + std::to_string(c) + ", " + std::to_string(c);
    test::writeFile(dir + "/" + name,
                    R"({"version": 1, "camera": {"position": [0, 6, 7], "target": [0, 0, 0], "fov_y_deg": 60},
      "ambient": [0.02, 0.02, 0.02],
      "lights": [{"type": "point", "position": [0.3, 4, -0.2], "color": [)" + rgb +
                        R"(], "attenuation": [0, 0, 1]}],
      "materials": {"grey": {"base_color": [0.8, 0.8, 0.8]}},
      "surfaces": [{"quad": {"origin": [-8, 0, 8], "u": [16, 0, 0], "v": [0, 0, -16]}, "material": "grey"}]})");
    return dir + "/" + name;
  };
  const std::string dim = write("dim.json", 0.02), bright = write("bright.json", 2.0);
  const auto renderView = [](const std::string& path, const char* method, bool brighten) {
    ViewDesc desc;
    desc.method = method;
    auto v = View::create(path, desc);
    EXPECT_TRUE(v.ok()) << v.error().message;
    if (!v.ok()) return render::Image{};
    test::pinLoadedLibraries();
    EXPECT_TRUE((*v)->render(0).ok());
    if (brighten) {
      EXPECT_TRUE((*v)->setLightColor(0, {2.0, 2.0, 2.0}).ok());
      EXPECT_TRUE((*v)->render(1).ok());
    }
    return toImage((*v)->readRgba(), 800, 480);
  };
  auto bright_scene = assets::loadScene(bright);
  ASSERT_TRUE(bright_scene.ok());
  const render::Image reference = referenceOf(*bright_scene);
  for (const char* method : {"modulate", "accumulate", "multi", "auto"}) {
    const render::Image edited = renderView(dim, method, true), loaded = renderView(bright, method, false);
    const render::ImageError to_loaded = render::compareImages(edited, loaded, {});
    const render::ImageError to_reference = render::compareImages(edited, reference, {});
    std::printf("%s, brightened 100x through the View: max %d levels from the bright file's %s, "
                "p99.9 %d, max %d from reference\n",
                method, to_loaded.max, method, to_reference.p999, to_reference.max);
    EXPECT_LE(to_loaded.max, 1) << method << ": the edit is not the scene it makes";
  }
}

TEST(Api, ErrorsAreValues) {
  auto missing = View::create("/nonexistent/scene.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().exitCode(), 3);
  EXPECT_NE(missing.error().message.find("/nonexistent/scene.json"), std::string::npos) << missing.error().message;
  ViewDesc bad;
  bad.method = "shiny";
  auto m = View::create(test::sourcePath(kScene), bad);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().exitCode(), 2);
  EXPECT_NE(m.error().message.find("(one of: unlit, reference, "), std::string::npos) << m.error().message;
  auto v = View::create(test::sourcePath(kScene));
  ASSERT_TRUE(v.ok());
  test::pinLoadedLibraries();
  EXPECT_EQ((*v)->setLightOn(6, false).error().exitCode(), 2);
  EXPECT_EQ((*v)->setLightColor(0, {-1, 0, 0}).error().exitCode(), 2);
  EXPECT_EQ((*v)->setLightPosition(-1, {0, 0, 0}).error().exitCode(), 2);
  EXPECT_EQ((*v)->light(99).error().exitCode(), 2);
  EXPECT_EQ((*v)->swap().error().exitCode(), 2) << "no window of lucent's on surfaceless";
}

// The app's context: an EGL pbuffer the test makes, as an app would.
struct AppContext {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  bool make(int w, int h) {
    auto get = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    dpy = get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (!eglInitialize(dpy, nullptr, nullptr) || !eglBindAPI(EGL_OPENGL_ES_API)) return false;
    const EGLint cfg[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                          EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(dpy, cfg, &config, 1, &n) || n < 1) return false;
    const EGLint pb[] = {EGL_WIDTH, w, EGL_HEIGHT, h, EGL_NONE};
    const EGLint attrs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    surface = eglCreatePbufferSurface(dpy, config, pb);
    context = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attrs);
    return eglMakeCurrent(dpy, surface, surface, context);
  }
  ~AppContext() {
    if (dpy == EGL_NO_DISPLAY) return;
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroySurface(dpy, surface);
    eglDestroyContext(dpy, context);
  }
};

TEST(Api, RendersIntoTheAppsOwnContextAndFramebuffer) {
  ViewDesc none;
  none.platform = Platform::current;
  {
    // No context current yet: a platform error, not a crash.
    auto v = View::create(test::sourcePath(kScene), none);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().exitCode(), 4);
    EXPECT_NE(v.error().message.find("no EGL context is current"), std::string::npos) << v.error().message;
  }
  AppContext app;
  ASSERT_TRUE(app.make(800, 480));
  test::pinLoadedLibraries();
  std::vector<std::uint8_t> framebuffer(800 * 480 * 4), frame;
  {
    auto v = View::create(test::sourcePath(kScene), none);
    ASSERT_TRUE(v.ok()) << v.error().message;
    ASSERT_TRUE((*v)->render().ok());
    frame = (*v)->readRgba();
    // The app's framebuffer cleared to something else first.
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glClearColor(1, 0, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    ASSERT_TRUE((*v)->present().ok());
    glReadPixels(0, 0, 800, 480, GL_RGBA, GL_UNSIGNED_BYTE, framebuffer.data());
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  }
  // The context is the app's still: lucent destroyed nothing of it.
  EXPECT_EQ(eglGetCurrentContext(), app.context);
  render::Image fb(800, 480);
  for (int y = 0; y < 480; ++y) std::memcpy(fb.at(0, y), &framebuffer[size_t(479 - y) * 800 * 4], 800 * 4);
  for (size_t i = 3; i < fb.rgba.size(); i += 4) fb.rgba[i] = 255;
  EXPECT_EQ(render::compareImages(fb, toImage(frame, 800, 480), {}).max, 0);
  expectNearReference(fb, referenceOf(loadScene()), "app framebuffer");
}

}  // namespace
}  // namespace lucent
