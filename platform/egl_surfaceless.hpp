#pragma once
#include "platform/display.hpp"

namespace lucent {

// Mesa's EGL_PLATFORM_SURFACELESS_MESA: no window system, renders into FBOs
// (or a pbuffer where the driver lacks EGL_KHR_surfaceless_context).
Result<std::unique_ptr<Display>> createSurfacelessDisplay(const DisplayDesc& desc);

}  // namespace lucent
