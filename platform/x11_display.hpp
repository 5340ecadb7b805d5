#pragma once
#include "platform/display.hpp"

namespace lucent {

// An X11 window through EGL_PLATFORM_X11_KHR, on $DISPLAY: for development
// desktops (and Xvfb in the tests).
Result<std::unique_ptr<Display>> createX11Display(const DisplayDesc& desc);

}  // namespace lucent
