// A small app on lucent's API (include/lucent/lucent.hpp).
//   lucent_example SCENE OUT.png             lucent makes the (surfaceless) display
//   lucent_example SCENE OUT.ppm --own-context
//                                            the app makes its own EGL context and
//                                            pbuffer; lucent renders in it and
//                                            presents into the app's framebuffer
// Either way it switches light 0 off and on again, moves nothing, and writes
// the scene's frame 0 as lucent's reference would light it.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include <lucent/lucent.hpp>

namespace {

int fail(const lucent::Error& e) {
  std::fprintf(stderr, "lucent_example: %s\n", e.message.c_str());
  return e.exitCode();
}

// The app's own GLES2 context on a 800x480 pbuffer, current on this thread.
bool makeOwnContext(EGLDisplay* out_dpy) {
  auto getDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getDisplay) return false;
  EGLDisplay dpy = getDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, nullptr, nullptr) || !eglBindAPI(EGL_OPENGL_ES_API)) return false;
  const EGLint cfg[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_RED_SIZE, 8,
                        EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, cfg, &config, 1, &n) || n < 1) return false;
  const EGLint pb[] = {EGL_WIDTH, 800, EGL_HEIGHT, 480, EGL_NONE};
  const EGLint ctx[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  EGLSurface surface = eglCreatePbufferSurface(dpy, config, pb);
  EGLContext context = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx);
  *out_dpy = dpy;
  return surface != EGL_NO_SURFACE && context != EGL_NO_CONTEXT && eglMakeCurrent(dpy, surface, surface, context);
}

bool writePpm(const char* path, int w, int h, const std::vector<unsigned char>& rgba_bottom_up) {
  std::FILE* f = std::fopen(path, "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", w, h);
  for (int y = h - 1; y >= 0; --y)
    for (int x = 0; x < w; ++x) std::fwrite(&rgba_bottom_up[(size_t(y) * w + x) * 4], 1, 3, f);
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: lucent_example SCENE OUT.png  or  lucent_example SCENE OUT.ppm --own-context\n");
    return 2;
  }
  const bool own = argc > 3 && std::strcmp(argv[3], "--own-context") == 0;
  EGLDisplay dpy = EGL_NO_DISPLAY;
  if (own && !makeOwnContext(&dpy)) {
    std::fprintf(stderr, "lucent_example: cannot make an EGL context\n");
    return 4;
  }
  lucent::ViewDesc desc;
  desc.platform = own ? lucent::Platform::current : lucent::Platform::surfaceless;
  desc.width = 800;
  desc.height = 480;
  auto view = lucent::View::create(argv[1], desc);
  if (!view) return fail(view.error());
  lucent::View& v = **view;
  std::printf("%s: %d lights\n", lucent::version(), v.lightCount());
  if (v.lightCount() > 0) {
    if (auto s = v.setLightOn(0, false); !s) return fail(s.error());
    if (auto s = v.render(0); !s) return fail(s.error());
    std::printf("light 0 off: %llu passes\n", static_cast<unsigned long long>(v.stats().passes));
    if (auto s = v.setLightOn(0, true); !s) return fail(s.error());
  }
  if (auto s = v.render(0); !s) return fail(s.error());
  const lucent::FrameStats st = v.stats();
  std::printf("frame %d: %dx%d, %llu passes, %.2f ms, light maps %llu bytes\n", st.frame, st.width, st.height,
              static_cast<unsigned long long>(st.passes), st.frame_ms,
              static_cast<unsigned long long>(st.light_map_bytes));
  if (!own) {
    if (auto s = v.savePng(argv[2]); !s) return fail(s.error());
    return 0;
  }
  // Into the app's framebuffer (the pbuffer), then read as the app would.
  if (auto s = v.present(800, 480, 0); !s) return fail(s.error());
  std::vector<unsigned char> px(800 * 480 * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glReadPixels(0, 0, 800, 480, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  if (glGetError() != GL_NO_ERROR || !writePpm(argv[2], 800, 480, px)) {
    std::fprintf(stderr, "lucent_example: cannot read or write the frame\n");
    return 4;
  }
  view->reset();  // lucent's GL names go while the app's context lives
  eglTerminate(dpy);
  return 0;
}
