// Prints what the first connected connector's CRTC shows, as
// "crtc <id> fb <framebuffer> <W>x<H>", for the VM test to check that
// lucent's KMS backend gave the screen back as it found it.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

#include <xf86drm.h>
#include <xf86drmMode.h>

int main(int argc, char** argv) {
  const char* dev = argc > 1 ? argv[1] : "/dev/dri/card0";
  const int fd = open(dev, O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    std::perror(dev);
    return 1;
  }
  drmModeRes* res = drmModeGetResources(fd);
  if (!res) return 1;
  for (int i = 0; i < res->count_connectors; ++i) {
    drmModeConnector* c = drmModeGetConnector(fd, res->connectors[i]);
    if (!c) continue;
    if (c->connection == DRM_MODE_CONNECTED && c->encoder_id) {
      drmModeEncoder* e = drmModeGetEncoder(fd, c->encoder_id);
      drmModeCrtc* crtc = e ? drmModeGetCrtc(fd, e->crtc_id) : nullptr;
      if (crtc) {
        std::printf("crtc %u fb %u %dx%d\n", crtc->crtc_id, crtc->buffer_id, crtc->mode_valid ? crtc->mode.hdisplay : 0,
                    crtc->mode_valid ? crtc->mode.vdisplay : 0);
        return 0;
      }
    }
    drmModeFreeConnector(c);
  }
  std::printf("crtc none\n");
  return 0;
}
