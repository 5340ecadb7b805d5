#include "support/x11_capture.hpp"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace lucent::test {

render::Image captureTopWindow(const std::string& display) {
  ::Display* x = XOpenDisplay(display.c_str());
  if (!x) return render::Image();
  render::Image img;
  Window root = DefaultRootWindow(x), parent = 0, *children = nullptr;
  unsigned n = 0;
  if (XQueryTree(x, root, &root, &parent, &children, &n) && n > 0) {
    for (unsigned i = n; i-- > 0 && img.rgba.empty();) {
      XWindowAttributes a;
      if (!XGetWindowAttributes(x, children[i], &a) || a.map_state != IsViewable) continue;
      XImage* xi = XGetImage(x, children[i], 0, 0, unsigned(a.width), unsigned(a.height), AllPlanes, ZPixmap);
      if (!xi) continue;
      img = render::Image(a.width, a.height);
      for (int y = 0; y < a.height; ++y)
        for (int xx = 0; xx < a.width; ++xx) {
          const unsigned long p = XGetPixel(xi, xx, y);
          unsigned char* o = &img.rgba[(size_t(y) * a.width + xx) * 4];
          o[0] = (p >> 16) & 255;
          o[1] = (p >> 8) & 255;
          o[2] = p & 255;
          o[3] = 255;
        }
      XDestroyImage(xi);
    }
  }
  if (children) XFree(children);
  XCloseDisplay(x);
  return img;
}

}  // namespace lucent::test
