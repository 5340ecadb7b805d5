#include "support/background_process.hpp"

#include "support/run_command.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace lucent::test {

BackgroundProcess::BackgroundProcess(std::vector<std::string> argv, const std::string& log,
                                     const std::map<std::string, std::string>& extra_env)
    : log_(log) {
  std::vector<std::string> envStrings = environmentWith(extra_env);
  std::vector<char*> cargv, cenv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  for (auto& e : envStrings) cenv.push_back(e.data());
  cenv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own group, so its children (weston's shell clients) end with it.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  if (posix_spawn(&pid, cargv[0], &fa, &attr, cargv.data(), cenv.data()) == 0) pid_ = pid;
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
}

bool BackgroundProcess::running() const { return pid_ > 0 && status_ < 0 && ::kill(pid_, 0) == 0; }

void BackgroundProcess::signal(int sig) const {
  if (pid_ > 0 && status_ < 0) ::kill(pid_, sig);
}

int BackgroundProcess::wait(double seconds) {
  if (pid_ <= 0) return status_;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (status_ < 0) {
    int st = 0;
    const pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      break;
    }
    if (r < 0 || std::chrono::steady_clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status_;
}

void BackgroundProcess::stop() {
  if (pid_ <= 0) return;
  ::kill(-pid_, SIGTERM);
  if (wait(5) < 0) {
    ::kill(-pid_, SIGKILL);
    wait(5);
  }
  // The group's other members (shell clients) too, if any lingered.
  ::kill(-pid_, SIGKILL);
  pid_ = 0;
}

bool waitFor(double seconds, const std::function<bool()>& pred) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

Xvfb startXvfb(int width, int height, const std::string& log_dir) {
  Xvfb x;
  if (access("/usr/bin/Xvfb", X_OK) != 0) return x;
  // A free number: no socket and no lock file; from the pid, so parallel
  // test processes do not race for the same one.
  for (int n = 100 + getpid() % 400, tries = 0; tries < 50; ++tries, ++n) {
    const std::string num = std::to_string(n);
    const std::string sock = std::string("/tmp/.X11-unix/X").append(num);
    const std::string lock = std::string("/tmp/.X").append(num).append("-lock");
    const std::string name = std::string(":").append(num);
    if (access(sock.c_str(), F_OK) == 0 || access(lock.c_str(), F_OK) == 0) continue;
    BackgroundProcess p({"/usr/bin/Xvfb", name, "-screen", "0",
                         std::to_string(width) + "x" + std::to_string(height) + "x24", "-nolisten", "tcp"},
                        log_dir + "/xvfb.log");
    if (waitFor(10, [&] { return access(sock.c_str(), F_OK) == 0 || !p.running(); }) && p.running()) {
      x.process = std::move(p);
      x.display = name;
      return x;
    }
  }
  return x;
}

namespace {

Weston startWestonWith(std::vector<std::string> args, std::map<std::string, std::string> env,
                       const std::string& log_dir) {
  Weston w;
  if (access("/usr/bin/weston", X_OK) != 0) return w;
  w.runtime_dir = log_dir + "/xdg";
  std::filesystem::create_directories(w.runtime_dir);
  chmod(w.runtime_dir.c_str(), 0700);
  w.socket = "lucent-test-" + std::to_string(getpid());
  args.insert(args.begin(), "/usr/bin/weston");
  args.push_back("--socket=" + w.socket);
  args.push_back("--idle-time=0");
  env["XDG_RUNTIME_DIR"] = w.runtime_dir;
  w.process = BackgroundProcess(args, log_dir + "/weston.log", env);
  const std::string sock = w.runtime_dir + "/" + w.socket;
  if (!waitFor(15, [&] { return access(sock.c_str(), F_OK) == 0 || !w.process.running(); }) ||
      !w.process.running())
    w.socket.clear();
  return w;
}

}  // namespace

Weston startWeston(int width, int height, const std::string& log_dir) {
  return startWestonWith({"--backend=headless-backend.so", "--use-pixman", "--width=" + std::to_string(width),
                          "--height=" + std::to_string(height)},
                         {}, log_dir);
}

Weston startWestonOnX(int width, int height, const std::string& x_display, const std::string& log_dir) {
  return startWestonWith({"--backend=x11-backend.so", "--use-pixman", "--shell=kiosk-shell.so",
                          "--width=" + std::to_string(width), "--height=" + std::to_string(height)},
                         {{"DISPLAY", x_display}}, log_dir);
}

}  // namespace lucent::test
