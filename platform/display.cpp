#include "platform/display.hpp"

#include "platform/egl_surfaceless.hpp"

namespace lucent {

const char* backendName(Backend b) {
  switch (b) {
    case Backend::surfaceless: return "surfaceless";
  }
  return "unknown";
}

Result<std::unique_ptr<Display>> Display::create(const DisplayDesc& desc) {
  switch (desc.backend) {
    case Backend::surfaceless: return createSurfacelessDisplay(desc);
  }
  return platformError("unknown display backend");
}

}  // namespace lucent
