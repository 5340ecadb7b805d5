// Only GLES 2.0 is called: a render of every method traced with apitrace
// (Debian's apitrace, `apitrace trace --api egl`, then `apitrace dump`). Every
// gl* call must be a GLES 2.0 core entry point (GLES2/gl2.h) or belong to an
// extension (GLES2/gl2ext.h) that lucent saw on the context (after
// LUCENT_DISABLE_EXTENSIONS, as `lucent info` lists them).
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "support/run_command.hpp"

namespace {

using namespace lucent::test;

// The gl* name a GL_APICALL declaration declares, or "" (no std::regex:
// GCC 12's warns under the sanitizers).
std::string declaredEntryPoint(const std::string& line) {
  if (line.rfind("GL_APICALL", 0) != 0) return "";
  const size_t at = line.find("GL_APIENTRY gl");
  if (at == std::string::npos) return "";
  const size_t begin = at + 12, end = line.find_first_of(" (", begin);
  return line.substr(begin, end - begin);
}

// "123 glFoo(..." -> "glFoo": apitrace dump's call lines.
std::string tracedCall(const std::string& line) {
  size_t i = 0;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') ++i;
  if (i == 0 || i >= line.size() || line[i] != ' ') return "";
  const size_t end = line.find('(', i + 1);
  if (end == std::string::npos) return "";
  const std::string name = line.substr(i + 1, end - i - 1);
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return "";
  return name;
}

constexpr const char* kApitrace = "/usr/bin/apitrace";

std::set<std::string> coreEntryPoints() {
  std::set<std::string> out;
  std::ifstream in("/usr/include/GLES2/gl2.h");
  for (std::string line; std::getline(in, line);)
    if (const std::string fn = declaredEntryPoint(line); !fn.empty()) out.insert(fn);
  return out;
}

// Entry point -> the extension whose #ifndef block in gl2ext.h declares it.
std::map<std::string, std::string> extensionEntryPoints() {
  std::map<std::string, std::string> out;
  std::ifstream in("/usr/include/GLES2/gl2ext.h");
  std::string current;
  for (std::string line; std::getline(in, line);) {
    // "#ifndef GL_KHR_debug" opens an extension's block ("#ifndef GL_APIENTRYP" does not).
    if (line.rfind("#ifndef GL_", 0) == 0 && line.find('_', 11) != std::string::npos) current = line.substr(8);
    else if (const std::string fn = declaredEntryPoint(line); !fn.empty() && !current.empty()) out[fn] = current;
  }
  return out;
}

std::set<std::string> lucentExtensions(const std::map<std::string, std::string>& env) {
  const CommandResult info = runLucent({"info"}, env);
  std::set<std::string> out;
  std::istringstream in(info.out);
  bool listing = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("extensions (", 0) == 0) listing = true;
    else if (line.rfind("disabled by", 0) == 0) listing = false;
    else if (listing && line.rfind("  GL_", 0) == 0) out.insert(line.substr(2));
  }
  return out;
}

class Gles2Api : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::string(LUCENT_EMULATOR).empty()) GTEST_SKIP() << "apitrace traces native binaries only";
#ifdef LUCENT_SANITIZE
    GTEST_SKIP() << "apitrace's preload cannot come before the sanitizer runtime";
#endif
    if (!std::filesystem::exists(kApitrace)) GTEST_SKIP() << "apitrace is not installed (tools/deps.sh installs it)";
    if (!std::filesystem::exists("/usr/include/GLES2/gl2.h")) GTEST_SKIP() << "no GLES2 headers";
  }
};

TEST_F(Gles2Api, EveryMethodCallsOnlyGles2CoreOrAdvertisedExtensions) {
  const std::set<std::string> core = coreEntryPoints();
  const std::map<std::string, std::string> ext = extensionEntryPoints();
  ASSERT_EQ(core.size(), 142u) << "GLES 2.0 has 142 entry points";
  ASSERT_GT(ext.size(), 100u);
  const std::map<std::string, std::string> env;  // this run's (tools/test.sh may hide extensions)
  const std::set<std::string> have = lucentExtensions(env);
  ASSERT_FALSE(have.empty());

  const std::string dir = tempDir();
  std::set<std::string> seen;
  // The room: textures, a Draco mesh (curved, per pixel), planar pieces,
  // a spot; merged bakes, accumulate makes its light buffer.
  for (const char* m : {"reference", "reference_mediump", "vertex", "modulate", "accumulate", "merged", "multi",
                        "auto", "unlit"}) {
    const std::string trace = dir + "/" + m + ".trace";
    const CommandResult t = runCommand({kApitrace, "trace", "--api", "egl", "-o", trace, LUCENT_BINARY, "render",
                                        sourcePath("assets/scenes/gltf_room.json"), "-o", dir + "/o.png",
                                        "--size", "160x96", "--frames", "2", "--method", m},
                                       env);
    ASSERT_EQ(t.exit_code, 0) << m << ": " << t.err;
    const CommandResult d = runCommand({kApitrace, "dump", "--color=never", trace});
    ASSERT_EQ(d.exit_code, 0) << d.err;
    std::istringstream in(d.out);
    int calls = 0;
    for (std::string line; std::getline(in, line);) {
      const std::string fn = tracedCall(line);
      if (fn.empty()) continue;
      ++calls;
      if (fn.rfind("egl", 0) == 0) continue;  // EGL is the platform's, not GLES
      seen.insert(fn);
      if (core.count(fn)) continue;
      auto e = ext.find(fn);
      if (e == ext.end()) {
        ADD_FAILURE() << m << ": " << fn << " is neither GLES 2.0 core nor a GLES2 extension";
      } else if (!have.count(e->second)) {
        ADD_FAILURE() << m << ": " << fn << " needs " << e->second << ", which lucent did not see";
      }
    }
    EXPECT_GT(calls, 50) << m << ": the trace holds the render";
  }
  EXPECT_TRUE(seen.count("glDrawArrays"));
  // An extension entry point the checker must have let through: the reset
  // query each frame, called only where GL_KHR_robustness is seen.
  EXPECT_EQ(seen.count("glGetGraphicsResetStatusKHR") > 0, have.count("GL_KHR_robustness") > 0);
  EXPECT_TRUE(seen.count("glBlendFunc"));
  std::filesystem::remove_all(dir);
}

}  // namespace
