// The app-facing View (include/lucent/lucent.hpp) over the display, the
// scene loader and the renderer.
#include <chrono>

#include "lucent/lucent.hpp"

#include "assets/png.hpp"
#include "assets/profile_file.hpp"
#include "assets/scene_file.hpp"
#include "platform/display.hpp"
#include "lighting/method.hpp"
#include "render/renderer.hpp"

namespace lucent {

struct View::Impl {
  std::unique_ptr<Display> display;
  render::Scene scene;
  std::vector<render::Light> lights;  // as loaded, and as the app set them
  std::vector<bool> on;
  std::vector<bool> placed;  // the app gave a position: no orbit
  std::unique_ptr<render::Renderer> renderer;
  render::Method method = render::Method::automatic;
  std::string method_name = "auto";
  int frame = -1;
  double frame_ms = 0;

  // The scene the renderer reads: the app's lights, off ones dark.
  void syncLights() {
    for (size_t i = 0; i < lights.size(); ++i) {
      render::Light l = lights[i];
      if (!on[i]) l.color = glm::dvec3(0);
      if (placed[i]) l.orbit.enabled = false;
      scene.lights[i] = l;
    }
  }
  Status check(int index) const {
    if (index < 0 || size_t(index) >= lights.size())
      return usageError("light " + std::to_string(index) + " does not exist (the scene has " +
                        std::to_string(lights.size()) + ")");
    return {};
  }
};

std::vector<std::string> methodNames() {
  std::vector<std::string> out;
  for (const render::MethodInfo& m : render::methods()) out.push_back(m.name);
  return out;
}

View::View(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
View::~View() {
  if (!impl_) return;
  impl_->renderer.reset();  // its GL names go while the display is alive
  impl_->display.reset();
}

Result<std::unique_ptr<View>> View::create(const std::string& scene_path, const ViewDesc& desc) {
  auto impl = std::make_unique<Impl>();
  if (!desc.method.empty()) {
    auto m = render::parseMethod(desc.method);
    if (!m) return usageError("unknown method '" + desc.method + "' (one of: " + render::methodNames() + ")");
    impl->method = *m;
    impl->method_name = desc.method;
  }
  if (desc.width < 0 || desc.height < 0) return usageError("the frame size must not be negative");
  auto scene = assets::loadScene(scene_path);
  if (!scene) return scene.error();
  impl->scene = std::move(scene.value());
  impl->lights = impl->scene.lights;
  impl->on.assign(impl->lights.size(), true);
  impl->placed.assign(impl->lights.size(), false);

  if (desc.platform == Platform::current) {
    auto d = Display::wrapCurrent();
    if (!d) return d.error();
    impl->display = std::move(d.value());
  } else {
    DisplayDesc dd;
    dd.backend = desc.platform == Platform::x11       ? Backend::x11
                 : desc.platform == Platform::wayland ? Backend::wayland
                 : desc.platform == Platform::kms     ? Backend::kms
                                                      : Backend::surfaceless;
    dd.width = desc.width;
    dd.height = desc.height;
    dd.fullscreen = desc.fullscreen;
    dd.device = desc.device;
    dd.connector = desc.connector;
    dd.mode = desc.mode;
    dd.swap_interval = desc.swap_interval;
    auto d = Display::create(dd);
    if (!d) return d.error();
    impl->display = std::move(d.value());
  }
  Display& d = *impl->display;
  render::RendererDesc rd;
  if (!desc.profile.empty()) {
    auto costs = assets::loadProfile(desc.profile);
    if (!costs) return costs.error();
    rd.costs = *costs;
  }
  rd.width = desc.width > 0 ? desc.width : d.hasWindow() ? d.windowWidth() : kDefaultWidth;
  rd.height = desc.height > 0 ? desc.height : d.hasWindow() ? d.windowHeight() : kDefaultHeight;
  auto r = render::Renderer::create(d, impl->scene, rd);
  if (!r) return r.error();
  impl->renderer = std::move(r.value());
  return Result<std::unique_ptr<View>>(std::unique_ptr<View>(new View(std::move(impl))));
}

int View::lightCount() const { return int(impl_->lights.size()); }

Result<LightState> View::light(int index) const {
  if (Status s = impl_->check(index); !s) return s.error();
  const render::Light& l = impl_->lights[size_t(index)];
  const glm::dvec3 p = impl_->placed[size_t(index)] ? l.position
                                                     : render::lightPositionAt(l, std::max(impl_->frame, 0));
  LightState st;
  st.position = {p.x, p.y, p.z};
  st.color = {l.color.x, l.color.y, l.color.z};
  st.on = impl_->on[size_t(index)];
  return st;
}

Status View::setLight(int index, const LightState& light) {
  if (Status s = setLightPosition(index, light.position); !s) return s;
  if (Status s = setLightColor(index, light.color); !s) return s;
  return setLightOn(index, light.on);
}

Status View::setLightPosition(int index, const Vec3& p) {
  if (Status s = impl_->check(index); !s) return s;
  for (double v : p)
    if (!(std::abs(v) <= render::kMaxCoordinate)) return usageError("light position out of range (|x| <= 2^62)");
  impl_->lights[size_t(index)].position = {p[0], p[1], p[2]};
  impl_->placed[size_t(index)] = true;
  return {};
}

Status View::setLightColor(int index, const Vec3& c) {
  if (Status s = impl_->check(index); !s) return s;
  for (double v : c)
    if (!(v >= 0 && v <= 1e6)) return usageError("light colour components must be in [0, 1e6]");
  impl_->lights[size_t(index)].color = {c[0], c[1], c[2]};
  return {};
}

Status View::setLightOn(int index, bool on) {
  if (Status s = impl_->check(index); !s) return s;
  impl_->on[size_t(index)] = on;
  return {};
}

Status View::render(int frame) {
  Impl& m = *impl_;
  m.frame = frame >= 0 ? frame : m.frame + 1;
  m.syncLights();
  const auto t0 = std::chrono::steady_clock::now();
  Status s = m.renderer->render(m.method, m.frame);
  if (!s && m.renderer->contextLost()) {
    if (Status rc = m.display->recreateContext(); !rc) return rc;
    if (Status rb = m.renderer->rebuild(); !rb) return rb;
    s = m.renderer->render(m.method, m.frame);
  }
  m.frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

Status View::present(int width, int height, unsigned framebuffer) {
  return impl_->renderer->present(width > 0 ? width : this->width(), height > 0 ? height : this->height(),
                                  framebuffer);
}

Status View::swap() {
  Display& d = *impl_->display;
  if (!d.hasWindow()) return usageError("swap(): this view has no window of lucent's (present() into the app's)");
  if (Status s = impl_->renderer->present(d.windowWidth(), d.windowHeight()); !s) return s;
  if (Status s = d.swapBuffers(); !s) return s;
  return d.pollEvents();
}

bool View::closeRequested() {
  (void)impl_->display->pollEvents();
  return impl_->display->closeRequested();
}

int View::width() const { return impl_->renderer->target().width(); }
int View::height() const { return impl_->renderer->target().height(); }

std::vector<std::uint8_t> View::readRgba() { return impl_->renderer->readback().rgba; }

Status View::savePng(const std::string& path) { return assets::writePng(path, impl_->renderer->readback()); }

FrameStats View::stats() const {
  const render::Renderer& r = *impl_->renderer;
  FrameStats st;
  st.method = impl_->method_name;
  st.width = width();
  st.height = height();
  st.frame = impl_->frame;
  st.frame_ms = impl_->frame_ms;
  st.passes = r.frameCounters().passes;
  st.draw_calls = r.frameCounters().draw_calls;
  st.light_map_bytes = render::usesLightMaps(impl_->method) ? r.lightMapBytes() : 0;
  st.texture_bytes = r.textureBytes();
  st.target_bytes = r.targetBytes();
  st.buffer_bytes = r.bufferBytes();
  st.frames_shown = impl_->display->framesPresented();
  st.warnings = impl_->scene.warnings;
  st.warnings.insert(st.warnings.end(), r.warnings().begin(), r.warnings().end());
  return st;
}

const char* version() { return "lucent " LUCENT_VERSION; }

}  // namespace lucent
