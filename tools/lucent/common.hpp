#pragma once
// What the command's subcommands share: the one-line error and its exit
// code (docs/architecture.md, "Errors and exit codes"), and --size.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <cstdlib>
#include <memory>
#include <optional>

#include "assets/png.hpp"
#include "assets/profile_file.hpp"
#include "lighting/method.hpp"
#include "platform/display.hpp"
#include "platform/result.hpp"
#include "render/renderer.hpp"
#include "tools/lucent/progress.hpp"

namespace lucent::tools {

// --profile: the file's cost profile, or llvmpipe's built in when empty.
inline Result<render::CostProfile> profileOrDefault(const std::string& path) {
  if (path.empty()) return render::CostProfile{};
  return assets::loadProfile(path);
}

// Every method's name, in the order lists show them.
inline std::vector<std::string> methodWords() {
  std::vector<std::string> out;
  for (const render::MethodInfo& m : render::methods()) out.push_back(m.name);
  return out;
}

// The reference at `frame` on the same renderer, with the pixels its draws
// cover: what a method's image is measured against (bench, render
// --compare, view's c).
struct ReferenceImage {
  render::Image image;
  std::vector<std::uint8_t> covered;
};
inline Result<ReferenceImage> renderReference(render::Renderer& r, int frame) {
  if (Status s = r.render(render::Method::reference, frame); !s) return s.error();
  ReferenceImage ref{r.readback(), {}};
  r.countFragments(&ref.covered);
  return ref;
}

inline int fail(const Error& e) {
  std::fprintf(stderr, "lucent: %s\n", e.message.c_str());
  return e.exitCode();
}

// A text output (--stats, plan's -o): "-" is standard output, else a file
// written whole or not at all.
inline Status checkTextOutput(const std::string& path) {
  return path == "-" ? Status{} : assets::checkOutputPath(path);
}
inline Status writeTextOutput(const std::string& path, const std::string& text) {
  if (path != "-") return assets::writeFileAtomic(path, text);
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
    return usageError("standard output: cannot write");
  return {};
}

// Loader and renderer notes (what was skipped or changed), one line each.
inline void printWarnings(const std::vector<std::string>& lines) {
  for (const std::string& w : lines) std::fprintf(stderr, "lucent: warning: %s\n", w.c_str());
}

// A surfaceless display made with these environment switches set (the
// capability probe reads them), then put back as they were: how the bench
// stands in for another device.
using EnvSwitches = std::vector<std::pair<const char*, const char*>>;
inline Result<std::unique_ptr<Display>> displayAs(const EnvSwitches& env, int width, int height) {
  std::vector<std::pair<const char*, std::optional<std::string>>> saved;
  for (const auto& [k, v] : env) {
    const char* old = std::getenv(k);
    saved.emplace_back(k, old ? std::optional<std::string>(old) : std::nullopt);
    ::setenv(k, v, 1);
  }
  DisplayDesc dd;
  dd.width = width;
  dd.height = height;
  auto display = Display::create(dd);
  for (const auto& [k, v] : saved) {
    if (v) ::setenv(k, v->c_str(), 1);
    else ::unsetenv(k);
  }
  return display;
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
