#pragma once
// A server or command a test starts and ends itself (Xvfb, weston, a
// kiosk), in its own process group, ended by that id: SIGTERM, then SIGKILL
// after a grace period, so nothing outlives the test.
#include <sys/types.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace lucent::test {

class BackgroundProcess {
 public:
  BackgroundProcess() = default;
  // argv[0] is a path; stdout and stderr go to `log`.
  BackgroundProcess(std::vector<std::string> argv, const std::string& log,
                    const std::map<std::string, std::string>& extra_env = {});
  ~BackgroundProcess() { stop(); }
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;
  BackgroundProcess(BackgroundProcess&& o) noexcept : pid_(o.pid_), status_(o.status_), log_(o.log_) { o.pid_ = 0; }
  BackgroundProcess& operator=(BackgroundProcess&& o) noexcept {
    if (this != &o) {
      stop();
      pid_ = o.pid_;
      status_ = o.status_;
      log_ = o.log_;
      o.pid_ = 0;
    }
    return *this;
  }

  bool running() const;
  pid_t pid() const { return pid_; }
  const std::string& log() const { return log_; }
  // Sends `sig` to the process alone (not its group).
  void signal(int sig) const;
  // Waits up to `seconds` for it to exit; its exit code (128 + signal when
  // killed), or -1 if it is still running.
  int wait(double seconds);
  // Ends the whole group (SIGTERM, then SIGKILL after 5 s) and reaps it.
  void stop();

 private:
  pid_t pid_ = 0;
  int status_ = -1;
  std::string log_;
};

// Polls until `pred` holds or `seconds` pass.
bool waitFor(double seconds, const std::function<bool()>& pred);

// An Xvfb of its own on a free display number; display() is ":N".
struct Xvfb {
  BackgroundProcess process;
  std::string display;
};
// Empty display when Xvfb is not installed or does not start.
Xvfb startXvfb(int width, int height, const std::string& log_dir);

// A headless weston (pixman renderer, desktop shell) on its own socket and
// XDG_RUNTIME_DIR. Its shell clients are in its process group.
struct Weston {
  BackgroundProcess process;
  std::string runtime_dir;
  std::string socket;
  std::map<std::string, std::string> env() const {
    return {{"XDG_RUNTIME_DIR", runtime_dir}, {"WAYLAND_DISPLAY", socket}};
  }
};
Weston startWeston(int width, int height, const std::string& log_dir);
// A weston whose output is a window on the X server `x_display` (its X11
// backend, pixman, kiosk shell: a client's toplevel fills the output at the
// window's top left), so that X input (xdotool's XTest) reaches its Wayland
// clients as a seat's pointer and keyboard.
Weston startWestonOnX(int width, int height, const std::string& x_display, const std::string& log_dir);

}  // namespace lucent::test
