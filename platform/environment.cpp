#include "platform/environment.hpp"

#include <cstdlib>

#include "platform/caps.hpp"
#include "platform/gl_alloc.hpp"

namespace lucent {

bool switchOn(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0";
}

std::vector<std::string> environmentWarnings() {
  std::vector<std::string> out;
  // 0 and 1 are the documented values.
  for (const char* name : {"LUCENT_GLES2_MINIMUMS", "LUCENT_FORCE_PBUFFER", "LUCENT_DISABLE_FRAGMENT_HIGHP"}) {
    const char* v = std::getenv(name);
    const std::string value = v ? v : "";
    if (!value.empty() && value != "0" && value != "1")
      out.push_back(std::string(name) + ": '" + value + "' is taken as 1 (the switch takes 0 or 1)");
  }
  for (std::string& w : disabledExtensionWarnings()) out.push_back(std::move(w));
  for (std::string& w : injectionWarnings()) out.push_back(std::move(w));
  return out;
}

}  // namespace lucent
