#pragma once
// Progress on a terminal, for long runs of the lucent command and of soak
// (docs/command-line.md, "What it prints").
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>

namespace lucent::tools {

// "what: N of M" on stderr where it is a terminal, redrawn at most twice a
// second once a run has taken 2 s; nothing where stderr is a log or a pipe.
class Progress {
 public:
  Progress(std::string what, int total) : what_(std::move(what)), total_(total), tty_(::isatty(2) == 1) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { done(); }
  void at(int done_count) {
    if (!tty_) return;
    const auto t = Clock::now();
    if (t - start_ < std::chrono::seconds(2) || t - last_ < std::chrono::milliseconds(500)) return;
    last_ = t;
    std::fprintf(stderr, "\r%s: %d of %d\033[K", what_.c_str(), done_count, total_);
    shown_ = true;
  }
  // The line cleared, for what comes after it.
  void done() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  int total_;
  bool tty_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now(), last_{};
};

}  // namespace lucent::tools
