// The environment every test process runs in, set before any EGL call:
// Mesa's llvmpipe, GLES capped at 2.0 (docs/architecture.md, "Measuring"). Values already in
// the environment win, so a developer can point a run elsewhere. Children
// spawned by runLucent inherit it.
#include <cstdlib>

namespace {

struct TestEnvironment {
  TestEnvironment() {
    ::setenv("MESA_GLES_VERSION_OVERRIDE", "2.0", 0);
    ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    ::setenv("GALLIUM_DRIVER", "llvmpipe", 0);
#ifdef LUCENT_SANITIZE
    // Fewer driver threads under the sanitizers: LeakSanitizer's exit-time
    // tracer has been seen to crash (signal 11) stopping llvmpipe workers.
    ::setenv("LP_NUM_THREADS", "0", 0);
    // So is the shader disk cache's writer thread (seen when new variants
    // were compiled; reproducible through ctest, gone with the cache off).
    ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
#endif
  }
};
const TestEnvironment kEnvironment;

}  // namespace

#ifdef LUCENT_SANITIZE
// Mesa's llvmpipe keeps driver-lifetime allocations (LLVM JIT, screen
// singletons) past exit; they are not lucent's leaks. The GL fixture pins
// the driver so these frames stay symbolizable.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libLLVM\nleak:libgallium\nleak:swrast_dri\nleak:libEGL_mesa\nleak:libglapi\nleak:libdrm\n";
}
extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }
// LeakSanitizer's exit-time tracer crashed (signal 11 at a small address)
// walking the main thread's dynamic TLS that ASan's __tls_get_addr
// interceptor records: every ctest run of Reference.FloorWithPointAndSpotLights,
// never the same binary run directly. Without the interceptor the whole
// ASan suite passes with no leak reported.
extern "C" const char* __asan_default_options() { return "intercept_tls_get_addr=0"; }
#endif
