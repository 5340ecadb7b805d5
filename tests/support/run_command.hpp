#pragma once
// Runs the lucent binary (through qemu when cross-built) and captures it.
#include <map>
#include <string>
#include <vector>

namespace lucent::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

CommandResult runLucent(const std::vector<std::string>& args,
                        const std::map<std::string, std::string>& extra_env = {});
// As runLucent, on a pseudo-terminal (util-linux's script): what it writes
// to stdout and stderr both come back in out, with "\r\n" line ends.
CommandResult runLucentOnTerminal(const std::vector<std::string>& args);
// Any program (argv[0] a path), with this process's environment plus extra_env.
CommandResult runCommand(std::vector<std::string> argv, const std::map<std::string, std::string>& extra_env = {});

// This process's environment with `overrides` set, as "NAME=value" strings
// for posix_spawn (runCommand and BackgroundProcess).
std::vector<std::string> environmentWith(const std::map<std::string, std::string>& overrides);

std::string sourcePath(const std::string& relative);
// ../shared/data/draco beside the checkout: real Draco and glTF sample files
// (the Stanford bunny, Khronos' Box and Duck, Draco's own test meshes) that a
// bare clone lacks. Tests that read them skip without it, saying so:
//   if (!haveSharedData()) GTEST_SKIP() << kNoSharedData;
bool haveSharedData();
inline constexpr const char* kNoSharedData =
    "needs ../shared/data/draco (real Draco and glTF samples beside the checkout), which this clone lacks";
// A fresh empty folder for one test's files, removed with all it holds
// when the test process exits.
std::string tempDir();
bool fileExists(const std::string& path);
std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& text);
// A parameterized test's name from a file name: other than letters and
// digits, '_' ("cube_att.drc" -> "cube_att_drc").
inline std::string testName(std::string s) {
  for (char& c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
  return s;
}

}  // namespace lucent::test
