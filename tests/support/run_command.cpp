#include "support/run_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace lucent::test {

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string sourcePath(const std::string& relative) {
  return std::string(LUCENT_SOURCE_DIR) + "/" + relative;
}

namespace {
// Every folder tempDir made in this process, removed when it exits: a
// test's files are read within the test, and thousands of runs a day
// otherwise fill /tmp.
struct TempDirs {
  std::vector<std::string> made;
  ~TempDirs() {
    for (const std::string& dir : made) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }
};
TempDirs& tempDirs() {
  static TempDirs dirs;
  return dirs;
}
}  // namespace

std::string tempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "lucent-test-XXXXXX").string();
  char* dir = ::mkdtemp(tmpl.data());
  if (!dir) return std::string();
  tempDirs().made.emplace_back(dir);
  return std::string(dir);
}

bool fileExists(const std::string& path) { return std::filesystem::exists(path); }
std::string readFile(const std::string& path) { return slurp(path); }
void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

namespace {

// The lucent binary with `args`, behind the emulator where cross-built
// (LUCENT_EMULATOR is CMake's ;-list, e.g. "/usr/bin/qemu-aarch64-static").
std::vector<std::string> lucentArgv(const std::vector<std::string>& args) {
  std::vector<std::string> argv;
  std::stringstream emu(LUCENT_EMULATOR);
  for (std::string part; std::getline(emu, part, ';');)
    if (!part.empty()) argv.push_back(part);
  argv.push_back(LUCENT_BINARY);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

}  // namespace

CommandResult runLucent(const std::vector<std::string>& args,
                        const std::map<std::string, std::string>& extra_env) {
  return runCommand(lucentArgv(args), extra_env);
}

bool haveSharedData() { return std::filesystem::is_directory(sourcePath("../shared/data/draco")); }

CommandResult runLucentOnTerminal(const std::vector<std::string>& args) {
  // One shell word an argument, single-quoted.
  std::string cmd;
  for (const std::string& a : lucentArgv(args)) {
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    cmd += (cmd.empty() ? "" : " ") + q + "'";
  }
  return runCommand({"/usr/bin/script", "-qec", cmd, "/dev/null"});
}

std::vector<std::string> environmentWith(const std::map<std::string, std::string>& overrides) {
  std::map<std::string, std::string> env;
  for (char** e = environ; *e; ++e) {
    const char* eq = std::strchr(*e, '=');
    if (eq) env[std::string(*e, static_cast<size_t>(eq - *e))] = eq + 1;
  }
  for (const auto& [k, v] : overrides) env[k] = v;
  std::vector<std::string> out;
  for (const auto& [k, v] : env) out.push_back(k + "=" + v);
  return out;
}

CommandResult runCommand(std::vector<std::string> argv, const std::map<std::string, std::string>& extra_env) {
  // Leak checks run in the test processes, which pin Mesa's driver so its
  // exit-time allocations can be suppressed by name; the child does not pin
  // it, so its report would be unsymbolized driver frames.
  std::map<std::string, std::string> overrides = {{"ASAN_OPTIONS", "detect_leaks=0"}};
  for (const auto& [k, v] : extra_env) overrides[k] = v;
  std::vector<std::string> envStrings = environmentWith(overrides);

  std::vector<char*> cargv, cenv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  for (auto& e : envStrings) cenv.push_back(e.data());
  cenv.push_back(nullptr);

  const std::string dir = tempDir();
  const std::string outPath = dir + "/stdout", errPath = dir + "/stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  CommandResult r;
  if (posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), cenv.data()) == 0) {
    int status = 0;
    waitpid(pid, &status, 0);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  posix_spawn_file_actions_destroy(&fa);
  r.out = slurp(outPath);
  r.err = slurp(errPath);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace lucent::test
