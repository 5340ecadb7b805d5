#pragma once
// Collects GL errors: KHR_debug messages of type error (or high severity)
// where the extension exists, and glGetError always.
#include <string>
#include <vector>

#include "platform/display.hpp"

namespace lucent {

class GlErrorTrap {
 public:
  // Installs the KHR_debug callback on the current context when present.
  explicit GlErrorTrap(const Display& display);
  ~GlErrorTrap();
  GlErrorTrap(const GlErrorTrap&) = delete;
  GlErrorTrap& operator=(const GlErrorTrap&) = delete;

  bool usesKhrDebug() const { return khr_debug_; }
  // Errors since the last call, glGetError's included; empty when clean.
  std::vector<std::string> drain();

 private:
  const Display& display_;
  bool khr_debug_ = false;
  std::vector<std::string> messages_;
};

}  // namespace lucent
