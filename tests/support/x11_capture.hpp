#pragma once
// What an X server holds for a window, read back with XGetImage over a
// connection of the test's own: proof a frame reached the screen, not just
// the window's back buffer. Apart from other support files because Xlib's
// macros (Status, None, Bool) would clash with lucent's names.
#include <string>

#include "model/image.hpp"

namespace lucent::test {

// The topmost mapped child of the root window on `display` (":N"), as RGBA
// with alpha 255; an empty image when there is none.
render::Image captureTopWindow(const std::string& display);

}  // namespace lucent::test
