#include "platform/environment.hpp"

#include <cstdlib>
#include <sstream>

namespace lucent {

namespace {

std::string value(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::vector<std::string> items(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text + ",") {
    if (c == ',' || c == ' ') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  return out;
}

bool wholeNumber(const std::string& s) {
  return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

std::vector<std::string> environmentWarnings() {
  std::vector<std::string> out;
  // Switches: on when set to anything but "" or "0"; 0 and 1 are the documented values.
  for (const char* name : {"LUCENT_GLES2_MINIMUMS", "LUCENT_FORCE_PBUFFER", "LUCENT_DISABLE_FRAGMENT_HIGHP"}) {
    const std::string v = value(name);
    if (!v.empty() && v != "0" && v != "1")
      out.push_back(std::string(name) + ": '" + v + "' is taken as 1 (the switch takes 0 or 1)");
  }
  // Extension names (GL_..., EGL_...) or all.
  for (const std::string& e : items(value("LUCENT_DISABLE_EXTENSIONS")))
    if (e != "all" && e.rfind("GL_", 0) != 0 && e.rfind("EGL_", 0) != 0)
      out.push_back("LUCENT_DISABLE_EXTENSIONS: '" + e + "' is not an extension name (GL_..., EGL_... or all); it disables nothing");
  // KIND or KIND:COUNT, KIND one of the allocations gl_alloc names.
  for (const std::string& e : items(value("LUCENT_INJECT_OOM"))) {
    const size_t colon = e.find(':');
    const std::string kind = e.substr(0, colon);
    bool known = false;
    for (const char* k : {"all", "light_map", "merged", "light_buffer", "texture", "frame"}) known = known || kind == k;
    if (!known)
      out.push_back("LUCENT_INJECT_OOM: '" + kind +
                    "' is not an allocation (all, light_map, merged, light_buffer, texture, frame); it fails nothing");
    else if (colon != std::string::npos && !wholeNumber(e.substr(colon + 1)))
      out.push_back("LUCENT_INJECT_OOM: '" + e + "': the count after ':' is not a whole number");
  }
  return out;
}

}  // namespace lucent
