#pragma once
#include "platform/display.hpp"

namespace lucent {

// An xdg-shell toplevel on $WAYLAND_DISPLAY through EGL_PLATFORM_WAYLAND_KHR:
// the path for kiosk compositors (cage, weston's kiosk shell).
Result<std::unique_ptr<Display>> createWaylandDisplay(const DisplayDesc& desc);

}  // namespace lucent
