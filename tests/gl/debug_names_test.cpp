// KHR_debug names, seen as apitrace records them (docs/architecture.md,
// "Debug names"): every texture, buffer, program, framebuffer and
// renderbuffer lucent makes is labelled, every pass is in a debug group,
// and where the extensions are hidden no such call is made.
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "support/run_command.hpp"

namespace {

using namespace lucent::test;

const char* const kApitrace = "/usr/bin/apitrace";

// `lucent ARGS` traced, and the trace dumped as text.
std::string traceDump(const std::string& dir, const std::vector<std::string>& args,
                      const std::map<std::string, std::string>& env = {}) {
  std::vector<std::string> argv = {kApitrace, "trace", "--api", "egl", "-o", dir + "/t.trace", LUCENT_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandResult t = runCommand(argv, env);
  EXPECT_EQ(t.exit_code, 0) << t.err;
  const CommandResult d = runCommand({kApitrace, "dump", "--color=never", dir + "/t.trace"});
  EXPECT_EQ(d.exit_code, 0) << d.err;
  return d.out;
}

// The numbers that follow each `prefix` in the dump (std::regex is left
// out: GCC 12 warns inside it under ASan, and warnings are errors). With
// `labelled`, only those whose call goes on to a non-empty label.
std::set<std::string> numbersAfter(const std::string& text, const std::string& prefix, bool labelled = false) {
  std::set<std::string> out;
  for (size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at + 1)) {
    size_t end = at + prefix.size();
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    if (end == at + prefix.size()) continue;
    if (labelled) {
      const size_t line_end = text.find('\n', end);
      const size_t label = text.find("label = \"", end);
      if (label == std::string::npos || label > line_end || text[label + 9] == '"') continue;
    }
    out.insert(text.substr(at + prefix.size(), end - at - prefix.size()));
  }
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class DebugNames : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fileExists(kApitrace)) GTEST_SKIP() << "apitrace missing (Debian package apitrace, tools/deps.sh)";
    if (std::string(LUCENT_EMULATOR).size() > 0) GTEST_SKIP() << "apitrace's wrapper is the host's, not the emulated target's";
#ifdef LUCENT_SANITIZE
    GTEST_SKIP() << "apitrace preloads its wrapper, and ASan's runtime must come first";
#endif
  }
};

TEST_F(DebugNames, EveryObjectIsLabelledAndEveryPassGrouped) {
  const std::string dir = tempDir();
  // The demo under auto (maps, cookies, a merge, tables) and with its texture.
  const std::string dump = traceDump(dir, {"render", sourcePath("assets/scenes/demo.json"), "-o", dir + "/d.png",
                                           "--size", "80x48", "--frames", "6", "--stats", dir + "/s.json"});
  if (dump.find("glObjectLabelKHR") == std::string::npos && dump.find("GL_KHR_debug") == std::string::npos)
    GTEST_SKIP() << "this driver has no GL_KHR_debug";
  struct Kind {
    const char* gen;    // the call that makes a name, up to the name
    const char* label;  // glObjectLabelKHR's identifier
  };
  for (const Kind& k : {Kind{"glGenTextures(n = 1, textures = &", "GL_TEXTURE"},
                        Kind{"glGenBuffers(n = 1, buffers = &", "GL_BUFFER"},
                        Kind{"glGenFramebuffers(n = 1, framebuffers = &", "GL_FRAMEBUFFER"},
                        Kind{"glGenRenderbuffers(n = 1, renderbuffers = &", "GL_RENDERBUFFER"},
                        Kind{"glCreateProgram() = ", "GL_PROGRAM"}}) {
    const std::set<std::string> made = numbersAfter(dump, k.gen);
    const std::set<std::string> named =
        numbersAfter(dump, std::string("glObjectLabelKHR(identifier = ") + k.label + ", name = ", true);
    EXPECT_FALSE(made.empty()) << k.label;
    EXPECT_EQ(made, named) << k.label << ": every name made is labelled, and only those";
  }
  EXPECT_NE(dump.find("label = \"light map "), std::string::npos);
  EXPECT_NE(dump.find("label = \"frame colour\""), std::string::npos);
  // A group a pass: pushes and pops pair up, numbered from pass 1 each frame.
  const int pushes = count(dump, "glPushDebugGroupKHR(");
  EXPECT_GT(pushes, 6);
  EXPECT_EQ(pushes, count(dump, "glPopDebugGroupKHR("));
  EXPECT_NE(dump.find("message = \"pass 1: "), std::string::npos);
}

TEST_F(DebugNames, NoneWhereTheExtensionsAreHidden) {
  const std::string dir = tempDir();
  const std::string dump =
      traceDump(dir, {"render", sourcePath("assets/scenes/demo.json"), "-o", dir + "/d.png", "--size", "80x48"},
                {{"LUCENT_DISABLE_EXTENSIONS", "GL_KHR_debug,GL_EXT_debug_label,GL_EXT_debug_marker"}});
  EXPECT_NE(dump.find("glDrawArrays"), std::string::npos);
  for (const char* call : {"glObjectLabel", "glLabelObjectEXT", "glPushDebugGroup", "glPopDebugGroup", "glPushGroupMarkerEXT"})
    EXPECT_EQ(dump.find(call), std::string::npos) << call;
}

}  // namespace
