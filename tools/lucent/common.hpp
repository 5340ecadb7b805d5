#pragma once
// What the command's subcommands share: the one-line error and its exit
// code (DESIGN section 9), and --size.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "platform/result.hpp"

namespace lucent::tools {

inline int fail(const Error& e) {
  std::fprintf(stderr, "lucent: %s\n", e.message.c_str());
  return e.exitCode();
}

// Loader and renderer notes (what was skipped or changed), one line each.
inline void printWarnings(const std::vector<std::string>& lines) {
  for (const std::string& w : lines) std::fprintf(stderr, "lucent: warning: %s\n", w.c_str());
}

inline Result<std::pair<int, int>> parseSize(const std::string& text) {
  const size_t x = text.find('x');
  // Up to 9 digits: a size past the device's limits is the platform's to
  // refuse (exit 4), with the limit in the message.
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (x == std::string::npos || !digits(text.substr(0, x)) || !digits(text.substr(x + 1)))
    return usageError("--size: expected WxH, got '" + text + "'");
  const int w = std::stoi(text.substr(0, x)), h = std::stoi(text.substr(x + 1));
  if (w < 1 || h < 1) return usageError("--size: width and height must be at least 1");
  return std::make_pair(w, h);
}

}  // namespace lucent::tools
