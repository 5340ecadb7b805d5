// The window backends against real servers the tests start and end
// themselves: X11 under Xvfb, Wayland under headless weston, GBM/KMS in a
// QEMU VM with a virtio-gpu display (tests/kms/kmsvm.sh). Each shows the
// glTF-free goal room lit by `auto` and holds what reached the screen to the
// reference's bounds (planned_test: p99.9 <= 3, max <= 6 at 800x480), and
// starts, stops (frames, SIGTERM, SIGINT) and restarts `lucent kiosk`.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "assets/png.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "platform/gl.hpp"
#include "lighting/image_metrics.hpp"
#include "render/renderer.hpp"
#include "support/background_process.hpp"
#include "support/gl_fixture.hpp"
#include "support/run_command.hpp"
#include "support/scoped_env.hpp"
#include "support/x11_capture.hpp"

namespace lucent {
namespace {

using render::Image;
using render::Method;

constexpr int kW = 800, kH = 480;
constexpr const char* kScene = "tests/scenes/goal_room_static.json";
// planned_test's bounds for auto on this scene at 800x480.
constexpr int kP999 = 3, kMax = 6;

render::RendererDesc sized(int w, int h) {
  render::RendererDesc d;
  d.width = w;
  d.height = h;
  return d;
}

// Framebuffer 0 of the current surface, top row first, alpha 255.
Image readWindow(int w, int h) {
  Image img(w, h);
  std::vector<std::uint8_t> rows(img.rgba.size());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < h; ++y) std::memcpy(img.at(0, y), &rows[size_t(h - 1 - y) * w * 4], size_t(w) * 4);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

render::ImageError diff(const Image& a, const Image& b) { return render::compareImages(a, b, {}); }

void expectWithinReference(const Image& shown, const Image& reference, const char* what) {
  ASSERT_EQ(shown.width, reference.width) << what;
  ASSERT_EQ(shown.height, reference.height) << what;
  const render::ImageError e = diff(shown, reference);
  std::printf("%s against reference: p99.9 %d, max %d levels\n", what, e.p999, e.max);
  EXPECT_LE(e.p999, kP999) << what;
  EXPECT_LE(e.max, kMax) << what;
}

// The reference and auto's frame on `d`, then auto presented and swapped
// `frames` times; the window's back buffer of the last one, before its swap.
struct Shown {
  Image reference, frame, back_buffer;
};
Shown renderOn(Display& d, const render::Scene& scene, int frames) {
  Shown s;
  auto ref = render::Renderer::create(d, scene, sized(kW, kH));
  EXPECT_TRUE(ref.ok()) << (ref.ok() ? "" : ref.error().message);
  if (!ref.ok()) return s;
  EXPECT_TRUE((*ref)->render(Method::reference, 0).ok());
  s.reference = (*ref)->readback();
  auto r = render::Renderer::create(d, scene, sized(kW, kH));
  EXPECT_TRUE(r.ok());
  if (!r.ok()) return s;
  for (int f = 0; f < frames; ++f) {
    EXPECT_TRUE((*r)->render(Method::automatic, 0).ok());
    Status p = (*r)->present(d.windowWidth(), d.windowHeight());
    EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
    if (f + 1 == frames) {
      s.back_buffer = readWindow(d.windowWidth(), d.windowHeight());
      s.frame = (*r)->readback();
      // readback() binds the frame target: framebuffer 0 again for the swap.
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      EXPECT_TRUE((*r)->present(d.windowWidth(), d.windowHeight()).ok());
    }
    Status sw = d.swapBuffers();
    EXPECT_TRUE(sw.ok()) << (sw.ok() ? "" : sw.error().message);
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  return s;
}

render::Scene loadScene() {
  auto s = assets::loadScene(test::sourcePath(kScene));
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s.ok() ? s.value() : render::Scene{};
}

bool contains(const std::string& file, const std::string& what) {
  std::ifstream f(file);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str().find(what) != std::string::npos;
}

nlohmann::json readJson(const std::string& path) {
  try {
    return nlohmann::json::parse(test::readFile(path));
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return {};
  }
}

// `lucent kiosk` on `platform`: two runs of 3 frames back to back (a
// supervisor's restart), then one stopped by `sig` mid-run; each exits 0
// with its summary.
void kioskStartsStopsAndRestarts(const std::string& platform, std::map<std::string, std::string> env,
                                 const std::vector<std::string>& extra = {}) {
  const std::string dir = test::tempDir();
  for (int run = 0; run < 2; ++run) {
    const std::string stats = dir + "/run" + std::to_string(run) + ".json";
    std::vector<std::string> args = {"kiosk", test::sourcePath(kScene), "--platform", platform, "--frames", "3",
                                     "--size", "320x200", "--stats", stats};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CommandResult r = test::runLucent(args, env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("lucent kiosk: done (frames): 3 frames"), std::string::npos) << r.err;
    const nlohmann::json j = readJson(stats);
    EXPECT_EQ(j.value("frames", 0), 3);
    EXPECT_EQ(j.value("ended", ""), "frames");
    EXPECT_EQ(j.value("platform", ""), platform);
    if (platform != "surfaceless") {
      EXPECT_GE(j.value("frames_shown", 0), 2) << j.dump();
    }
  }
  for (int sig : {SIGTERM, SIGINT}) {
    const std::string stats = dir + "/signal" + std::to_string(sig) + ".json";
    env["ASAN_OPTIONS"] = "detect_leaks=0";  // as runLucent's children
    std::vector<std::string> argv = {LUCENT_BINARY, "kiosk", test::sourcePath(kScene), "--platform", platform,
                                     "--size", "320x200", "--seconds", "120", "--stats", stats};
    argv.insert(argv.end(), extra.begin(), extra.end());
    test::BackgroundProcess k(argv, dir + "/kiosk.log", env);
    // The first per-second report: it is animating.
    ASSERT_TRUE(test::waitFor(60, [&] { return contains(k.log(), " s: ") || !k.running(); }))
        << test::readFile(k.log());
    ASSERT_TRUE(k.running()) << test::readFile(k.log());
    k.signal(sig);
    EXPECT_EQ(k.wait(30), 0) << test::readFile(k.log());
    const std::string name = sig == SIGTERM ? "SIGTERM" : "SIGINT";
    EXPECT_TRUE(contains(k.log(), "done (" + name + ")")) << test::readFile(k.log());
    EXPECT_EQ(readJson(stats).value("ended", ""), name);
  }
}

TEST(SurfacelessKiosk, StartsStopsAndRestarts) { kioskStartsStopsAndRestarts("surfaceless", {}); }

class WindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::string(LUCENT_EMULATOR).empty()) GTEST_SKIP() << "the servers are this machine's; not under qemu-user";
    dir_ = test::tempDir();
  }
  std::string dir_;
};

using X11 = WindowTest;

TEST_F(X11, ShowsTheFrameWithinTheReferenceBounds) {
  if (!backendBuilt(Backend::x11)) GTEST_SKIP() << "built without X11";
  test::Xvfb x = test::startXvfb(1280, 800, dir_);
  ASSERT_FALSE(x.display.empty()) << "Xvfb did not start: " << test::readFile(dir_ + "/xvfb.log");
  test::ScopedEnv env("DISPLAY", x.display);
  {
    DisplayDesc dd;
    dd.backend = Backend::x11;
    dd.width = kW;
    dd.height = kH;
    auto d = Display::create(dd);
    ASSERT_TRUE(d.ok()) << d.error().message;
    test::pinLoadedLibraries();
    EXPECT_TRUE((*d)->hasWindow());
    EXPECT_EQ((*d)->windowWidth(), kW);
    const Shown s = renderOn(**d, loadScene(), 2);
    EXPECT_EQ(diff(s.back_buffer, s.frame).max, 0) << "present() drew the frame texel for texel";
    // What the X server holds: the window's pixels, read over another connection.
    Image onScreen;
    EXPECT_TRUE(test::waitFor(5, [&] {
      onScreen = test::captureTopWindow(x.display);
      return !onScreen.empty() && diff(onScreen, s.frame).max == 0;
    })) << "the X server's copy of the window differs from the frame";
    expectWithinReference(onScreen, s.reference, "X11 window (XGetImage)");
    EXPECT_EQ((*d)->framesPresented(), 2u);
  }
  x.process.stop();
  EXPECT_FALSE(x.process.running());
}

TEST_F(X11, KioskStartsStopsAndRestarts) {
  if (!backendBuilt(Backend::x11)) GTEST_SKIP() << "built without X11";
  test::Xvfb x = test::startXvfb(1280, 800, dir_);
  ASSERT_FALSE(x.display.empty()) << test::readFile(dir_ + "/xvfb.log");
  kioskStartsStopsAndRestarts("x11", {{"DISPLAY", x.display}});
}

// --fullscreen takes the output's size (Xvfb's screen, weston's output).
void expectFullscreen(const std::string& platform, const std::map<std::string, std::string>& env) {
  const std::string stats = test::tempDir() + "/full.json";
  const test::CommandResult r = test::runLucent({"kiosk", test::sourcePath(kScene), "--platform", platform,
                                                 "--fullscreen", "--frames", "2", "--stats", stats},
                                                env);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = readJson(stats);
  EXPECT_EQ(j.value("width", 0), 1280) << j.dump();
  EXPECT_EQ(j.value("height", 0), 800) << j.dump();
}

TEST_F(X11, FullscreenTakesTheScreen) {
  if (!backendBuilt(Backend::x11)) GTEST_SKIP() << "built without X11";
  test::Xvfb x = test::startXvfb(1280, 800, dir_);
  ASSERT_FALSE(x.display.empty()) << test::readFile(dir_ + "/xvfb.log");
  expectFullscreen("x11", {{"DISPLAY", x.display}});
}

TEST_F(X11, NoServerIsAPlatformError) {
  const test::CommandResult r =
      test::runLucent({"kiosk", test::sourcePath(kScene), "--platform", "x11", "--frames", "1"}, {{"DISPLAY", ":987"}});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("X11: cannot open display ':987'"), std::string::npos) << r.err;
}

using Wayland = WindowTest;

TEST_F(Wayland, PresentsFramesWithinTheReferenceBounds) {
  if (!backendBuilt(Backend::wayland)) GTEST_SKIP() << "built without Wayland";
  test::Weston w = test::startWeston(1280, 800, dir_);
  ASSERT_FALSE(w.socket.empty()) << "weston did not start: " << test::readFile(dir_ + "/weston.log");
  {
    test::ScopedEnv rt("XDG_RUNTIME_DIR", w.runtime_dir);
    test::ScopedEnv wd("WAYLAND_DISPLAY", w.socket);
    DisplayDesc dd;
    dd.backend = Backend::wayland;
    dd.width = kW;
    dd.height = kH;
    auto d = Display::create(dd);
    ASSERT_TRUE(d.ok()) << d.error().message;
    test::pinLoadedLibraries();
    ASSERT_EQ((*d)->windowWidth(), kW);
    const int frames = 6;
    const Shown s = renderOn(**d, loadScene(), frames);
    EXPECT_EQ(diff(s.back_buffer, s.frame).max, 0);
    expectWithinReference(s.back_buffer, s.reference, "Wayland window (its buffer)");
    // Each swap waited for the one before it to be shown; the last comes.
    EXPECT_TRUE(test::waitFor(5, [&] {
      (void)(*d)->pollEvents();
      return (*d)->framesPresented() >= std::uint64_t(frames);
    })) << (*d)->framesPresented() << " frame callbacks for " << frames << " frames";
    EXPECT_GT((*d)->refreshHz(), 0);
  }
  w.process.stop();
  EXPECT_FALSE(w.process.running());
}

TEST_F(Wayland, KioskStartsStopsAndRestarts) {
  if (!backendBuilt(Backend::wayland)) GTEST_SKIP() << "built without Wayland";
  test::Weston w = test::startWeston(1280, 800, dir_);
  ASSERT_FALSE(w.socket.empty()) << test::readFile(dir_ + "/weston.log");
  kioskStartsStopsAndRestarts("wayland", w.env());
}

TEST_F(Wayland, FullscreenTakesTheOutput) {
  if (!backendBuilt(Backend::wayland)) GTEST_SKIP() << "built without Wayland";
  test::Weston w = test::startWeston(1280, 800, dir_);
  ASSERT_FALSE(w.socket.empty()) << test::readFile(dir_ + "/weston.log");
  expectFullscreen("wayland", w.env());
}

TEST_F(Wayland, NoCompositorIsAPlatformError) {
  const test::CommandResult r =
      test::runLucent({"kiosk", test::sourcePath(kScene), "--platform", "wayland", "--frames", "1"},
                      {{"XDG_RUNTIME_DIR", dir_}, {"WAYLAND_DISPLAY", "no-such-compositor"}});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("Wayland: cannot connect to 'no-such-compositor'"), std::string::npos) << r.err;
}

using Kms = WindowTest;

TEST_F(Kms, NoDrmDeviceIsAPlatformError) {
  if (!backendBuilt(Backend::kms)) GTEST_SKIP() << "built without GBM/KMS";
  // This machine has no /dev/dri; a named device that is not there either.
  if (access("/dev/dri/card0", F_OK) != 0) {
    const test::CommandResult r =
        test::runLucent({"kiosk", test::sourcePath(kScene), "--platform", "kms", "--frames", "1"});
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_NE(r.err.find("KMS: no DRM device"), std::string::npos) << r.err;
  }
  const test::CommandResult r = test::runLucent(
      {"kiosk", test::sourcePath(kScene), "--platform", "kms", "--device", "/dev/dri/card77", "--frames", "1"});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("KMS: /dev/dri/card77: No such file or directory"), std::string::npos) << r.err;
}

// "P6 W H 255\n" then RGB.
Image readPpm(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxv = 0;
  f >> magic >> w >> h >> maxv;
  f.get();
  if (magic != "P6" || w <= 0 || h <= 0 || maxv != 255) return Image();
  Image img(w, h);
  std::vector<char> rgb(size_t(w) * h * 3);
  f.read(rgb.data(), std::streamsize(rgb.size()));
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    for (int c = 0; c < 3; ++c) img.rgba[i * 4 + c] = std::uint8_t(rgb[i * 3 + c]);
    img.rgba[i * 4 + 3] = 255;
  }
  return img;
}

std::string lineAfter(const std::string& text, const std::string& key) {
  const size_t p = text.find(key);
  if (p == std::string::npos) return "";
  const size_t e = text.find_first_of("\r\n", p);  // the serial console ends lines with \r\n
  return text.substr(p + key.size(), e == std::string::npos ? std::string::npos : e - p - key.size());
}

TEST_F(Kms, ShowsTheFrameOnRealKmsInAVm) {
  if (!backendBuilt(Backend::kms)) GTEST_SKIP() << "built without GBM/KMS";
  if (access("/usr/bin/qemu-system-x86_64", X_OK) != 0 || access("/bin/busybox", X_OK) != 0)
    GTEST_SKIP() << "needs qemu-system-x86 and busybox-static (tools/deps.sh)";
  // The VM runs this machine's own binaries; sanitizer builds would crawl.
#ifdef LUCENT_SANITIZE
  GTEST_SKIP() << "release build only";
#endif
  const std::string lucent = LUCENT_BINARY, scene = test::sourcePath(kScene);
  const std::string crtc = LUCENT_KMS_CRTC;
  const std::string k = lucent + " kiosk " + scene + " --platform kms";
  const std::string script =
      "cd /run\n" +
      k + " --device /dev/dri/card7 --frames 1; echo NODEV-RC=$?\n" +
      k + " --mode 123x45 --frames 1; echo NOMODE-RC=$?\n" +
      k + " --connector HDMI-A-9 --frames 1; echo NOCONN-RC=$?\n" +
      "echo CRTC-BEFORE=$(" + crtc + ")\n" +
      k + " --connector 0 --mode 640x480 --frames 2 --stats /run/a.json; echo RUN1-RC=$?\n" +
      "echo CRTC-BETWEEN=$(" + crtc + ")\n" +
      k + " --mode 640x480 --stats /run/b.json 2>/run/b.log & p=$!\n" +
      "i=0; while ! grep -q ' s: ' /run/b.log && [ $i -lt 300 ]; do sleep 0.5; i=$((i+1)); done\n"
      "echo CRTC-SHOWING=$(" + crtc + ")\n"
      "echo SCREEN-READY; sleep 8; kill -TERM $p; wait $p; echo RUN2-RC=$?\n"
      "cat /run/b.log; echo STATS-B=$(tr -d '\\n' < /run/b.json)\n"
      "echo CRTC-AFTER=$(" + crtc + ")\n";
  const std::string work = std::getenv("LUCENT_KMSVM_DIR") ? std::getenv("LUCENT_KMSVM_DIR") : "/var/tmp/lucent-kmsvm";
  const std::string shot = dir_ + "/screen.ppm";
  const test::CommandResult vm = test::runCommand(
      {"/bin/bash", test::sourcePath("tests/kms/kmsvm.sh"), work, script, "SCREEN-READY", shot, "280"});
  const std::string log = test::readFile(work + "/serial.log");
  ASSERT_NE(log.find("GUEST-EXIT=0"), std::string::npos) << vm.err << log;
  std::printf("%s\n", log.substr(0, 4000).c_str());
  EXPECT_EQ(lineAfter(log, "NODEV-RC="), "4");
  EXPECT_EQ(lineAfter(log, "NOMODE-RC="), "4");
  EXPECT_EQ(lineAfter(log, "NOCONN-RC="), "4");
  EXPECT_NE(log.find("KMS: /dev/dri/card0: Virtual-1 has no mode 123x45 (modes: "), std::string::npos);
  EXPECT_NE(log.find("KMS: /dev/dri/card0: no connector 'HDMI-A-9' (connectors: Virtual-1 connected"),
            std::string::npos);
  EXPECT_EQ(lineAfter(log, "RUN1-RC="), "0");
  EXPECT_EQ(lineAfter(log, "RUN2-RC="), "0");
  EXPECT_NE(log.find("done (SIGTERM)"), std::string::npos);
  // The CRTC as lucent found it, after each run: restored.
  const std::string before = lineAfter(log, "CRTC-BEFORE=");
  EXPECT_NE(before.find("crtc "), std::string::npos) << before;
  EXPECT_EQ(lineAfter(log, "CRTC-BETWEEN="), before);
  EXPECT_EQ(lineAfter(log, "CRTC-AFTER="), before);
  EXPECT_NE(lineAfter(log, "CRTC-SHOWING="), before) << "lucent's framebuffer was on the CRTC while it ran";
  nlohmann::json b;
  try {
    b = nlohmann::json::parse(lineAfter(log, "STATS-B="));
  } catch (...) {
  }
  EXPECT_EQ(b.value("ended", ""), "SIGTERM");
  EXPECT_GE(b.value("frames_shown", 0), 1);
  // The screen, as QEMU's display saw it, against the reference at the mode's size.
  const Image screen = readPpm(shot);
  ASSERT_EQ(screen.width, 640) << "no screendump of the 640x480 mode";
  ASSERT_EQ(screen.height, 480);
  auto d = Display::create();
  ASSERT_TRUE(d.ok());
  test::pinLoadedLibraries();
  const render::Scene s = loadScene();
  auto ref = render::Renderer::create(**d, s, sized(640, 480));
  ASSERT_TRUE(ref.ok());
  ASSERT_TRUE((*ref)->render(Method::reference, 0).ok());
  expectWithinReference(screen, (*ref)->readback(), "KMS screen (QEMU screendump)");
}

// The installed package: examples/ built against it with find_package and
// with pkg-config (tests/install/check_install.sh), both builds run, both
// images held to the reference. In the display label (native, not rerun
// under the GL reruns' switches: it builds two projects).
TEST(Install, TheExampleBuildsAgainstThePackageBothWaysAndRenders) {
#ifdef LUCENT_SANITIZE
  GTEST_SKIP() << "the example links without the sanitizers";
#endif
  const std::string work = test::tempDir();
  const test::CommandResult r = test::runCommand({"/bin/bash", test::sourcePath("tests/install/check_install.sh"),
                                                  LUCENT_BUILD_DIR, work, test::sourcePath(kScene)});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << test::readFile(work + "/find_package.log")
                            << test::readFile(work + "/pkg_config.log");
  const std::string files = test::readFile(work + "/files.txt");
  std::printf("installed:\n%s", files.c_str());
  for (const char* f : {"./bin/lucent", "./include/lucent/lucent.hpp", "./include/lucent/result.hpp",
                        "./lib/liblucent.a", "./lib/cmake/lucent/lucentConfig.cmake",
                        "./lib/cmake/lucent/lucentConfigVersion.cmake", "./lib/cmake/lucent/lucentTargets.cmake",
                        "./lib/pkgconfig/lucent.pc"})
    EXPECT_NE(files.find(std::string(f) + "\n"), std::string::npos) << f;
  auto d = Display::create();
  ASSERT_TRUE(d.ok());
  test::pinLoadedLibraries();
  const render::Scene s = loadScene();
  auto ref = render::Renderer::create(**d, s, sized(kW, kH));
  ASSERT_TRUE(ref.ok());
  ASSERT_TRUE((*ref)->render(Method::reference, 0).ok());
  const Image want = (*ref)->readback();
  auto png = assets::readPng(work + "/find_package.png");
  ASSERT_TRUE(png.ok()) << png.error().message;
  expectWithinReference(*png, want, "example (find_package, lucent's display)");
  expectWithinReference(readPpm(work + "/pkg_config.ppm"), want, "example (pkg-config, the app's context)");
}

}  // namespace
}  // namespace lucent

namespace lucent {
namespace {

// lucent view driven by xdotool (XTest) on an Xvfb: a drag moves the camera
// and the frame the X server holds, a key switches the method, a bad edit of
// the scene file is one line and no crash, a good one reloads, q quits. On
// X11 the input goes to the view's window (`window`: xdotool's --window and
// its id); on Wayland to weston's output window, which the view fills (its
// kiosk shell), and weston hands it to the view as its seat's.
constexpr const char* kXdotool = "/usr/bin/xdotool";
constexpr const char* kNoXdotool = "xdotool missing (Debian package xdotool, tools/deps.sh)";

void viewOrbitsSwitchesMethodsAndReloadsItsScene(const std::string& dir, const std::string& platform,
                                                 const std::string& x_display,
                                                 std::map<std::string, std::string> view_env) {
  const char* xdotool = kXdotool;
  const std::string scene = dir + "/scene.json";
  const std::string text = test::readFile(test::sourcePath("tests/stability/h_1.json"));
  test::writeFile(scene, text);
  const std::map<std::string, std::string> x_env = {{"DISPLAY", x_display}};
  view_env["ASAN_OPTIONS"] = "detect_leaks=0";
  test::BackgroundProcess v({LUCENT_BINARY, "view", scene, "--platform", platform, "--size", "160x100", "--method",
                             "multi", "--seconds", "120"},
                            dir + "/view.log", view_env);
  const auto logHas = [&](const std::string& what) { return contains(v.log(), what); };
  ASSERT_TRUE(test::waitFor(60, [&] { return logHas("view: showing") || !v.running(); })) << test::readFile(v.log());
  std::vector<std::string> window;
  if (platform == "x11") {
    const test::CommandResult found = test::runCommand({xdotool, "search", "--sync", "--name", "lucent view"}, x_env);
    ASSERT_EQ(found.exit_code, 0) << found.err;
    window = {"--window", found.out.substr(0, found.out.find('\n'))};
  }
  // xdotool COMMAND [--window ID] ARGS... (buttons through XTest alone, at the pointer).
  const auto command = [&](const std::string& what, std::vector<std::string> args) {
    if (what == "mousemove" || what == "key") args.insert(args.begin(), window.begin(), window.end());
    args.insert(args.begin(), what);
    args.insert(args.begin(), xdotool);
    return args;
  };
  const auto run = [&](const std::string& what, const std::vector<std::string>& args) {
    const test::CommandResult r = test::runCommand(command(what, args), x_env);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  // The frame before: what the X server holds once the view shows one (a
  // lit floor, not one colour: weston's output is black until the view's
  // toplevel is mapped, and input before that reaches no client).
  Image before;
  ASSERT_TRUE(test::waitFor(30, [&] {
    before = test::captureTopWindow(x_display);
    return !before.empty() && std::any_of(before.rgba.begin(), before.rgba.end(),
                                          [&](unsigned char c) { return c != before.rgba[0] && c != 255; });
  })) << "no frame of the view's shown";
  run("mousemove", {"40", "40"});
  run("mousedown", {"1"});
  run("mousemove", {"100", "60"});
  run("mouseup", {"1"});
  EXPECT_TRUE(test::waitFor(20, [&] { return logHas("view: camera position"); })) << test::readFile(v.log());
  EXPECT_TRUE(test::waitFor(20, [&] {
    const Image after = test::captureTopWindow(x_display);
    return !after.empty() && diff(after, before).max > 0;
  })) << "the frame did not move with the drag";
  run("key", {"m"});
  EXPECT_TRUE(test::waitFor(20, [&] { return logHas("view: method merged"); })) << test::readFile(v.log());
  // Shift through the keymap: M is the previous method.
  run("key", {"M"});
  EXPECT_TRUE(test::waitFor(20, [&] { return logHas("view: method multi"); })) << test::readFile(v.log());
  // A bad edit: its one line, and the view goes on.
  test::writeFile(scene, R"({"version": 1, "colour": 1})");
  EXPECT_TRUE(test::waitFor(20, [&] { return logHas("colour: unknown key"); })) << test::readFile(v.log());
  EXPECT_TRUE(v.running());
  test::writeFile(scene, text);
  EXPECT_TRUE(test::waitFor(20, [&] { return logHas("view: reloaded"); })) << test::readFile(v.log());
  // The window goes on the key's press, so xdotool's release finds none: its status is not ours.
  (void)test::runCommand(command("key", {"q"}), x_env);
  EXPECT_EQ(v.wait(30), 0) << test::readFile(v.log());
}

TEST_F(X11, ViewOrbitsSwitchesMethodsAndReloadsItsScene) {
  if (!backendBuilt(Backend::x11)) GTEST_SKIP() << "built without X11";
  if (!test::fileExists(kXdotool)) GTEST_SKIP() << kNoXdotool;
  test::Xvfb x = test::startXvfb(640, 480, dir_);
  ASSERT_FALSE(x.display.empty()) << test::readFile(dir_ + "/xvfb.log");
  viewOrbitsSwitchesMethodsAndReloadsItsScene(dir_, "x11", x.display, {{"DISPLAY", x.display}});
}

TEST_F(Wayland, ViewOrbitsSwitchesMethodsAndReloadsItsScene) {
  if (!backendBuilt(Backend::wayland)) GTEST_SKIP() << "built without Wayland";
  if (!test::fileExists(kXdotool)) GTEST_SKIP() << kNoXdotool;
  test::Xvfb x = test::startXvfb(640, 480, dir_);
  ASSERT_FALSE(x.display.empty()) << test::readFile(dir_ + "/xvfb.log");
  test::Weston w = test::startWestonOnX(320, 200, x.display, dir_);
  ASSERT_FALSE(w.socket.empty()) << "weston did not start: " << test::readFile(dir_ + "/weston.log");
  viewOrbitsSwitchesMethodsAndReloadsItsScene(dir_, "wayland", x.display, w.env());
}

}  // namespace
}  // namespace lucent
