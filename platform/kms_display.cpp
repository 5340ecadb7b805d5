#include "platform/kms_display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gbm.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include "platform/egl_display.hpp"

namespace lucent {

namespace {

std::string connectorName(const drmModeConnector* c) {
  const char* type = drmModeGetConnectorTypeName(c->connector_type);
  return std::string(type ? type : "Unknown") + "-" + std::to_string(c->connector_type_id);
}

std::string modeName(const drmModeModeInfo& m) {
  return std::to_string(m.hdisplay) + "x" + std::to_string(m.vdisplay) + "@" + std::to_string(m.vrefresh);
}

// "WxH" or "WxH@R" into its numbers (R 0 when absent).
bool parseMode(const std::string& s, int* w, int* h, int* r) {
  *r = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%dx%d@%d%c", w, h, r, &tail) == 3) return *w > 0 && *h > 0 && *r > 0;
  *r = 0;
  return std::sscanf(s.c_str(), "%dx%d%c", w, h, &tail) == 2 && *w > 0 && *h > 0;
}

// An open DRM card and the connector, mode and CRTC chosen on it.
struct KmsOutput {
  int fd = -1;
  std::string device;
  drmModeConnector* connector = nullptr;
  drmModeModeInfo mode{};
  uint32_t crtc = 0;
};

// Chooses the connector and mode `desc` asks for on the card open at `fd`;
// an empty result with `why` set when there is none.
bool chooseOutput(int fd, const DisplayDesc& desc, KmsOutput* out, std::string* why) {
  drmModeRes* res = drmModeGetResources(fd);
  if (!res) {
    *why = "no KMS resources (not a modesetting device)";
    return false;
  }
  std::string seen;
  drmModeConnector* chosen = nullptr;
  for (int i = 0; i < res->count_connectors && !chosen; ++i) {
    drmModeConnector* c = drmModeGetConnector(fd, res->connectors[i]);
    if (!c) continue;
    const std::string name = connectorName(c);
    const bool connected = c->connection == DRM_MODE_CONNECTED && c->count_modes > 0;
    seen += (seen.empty() ? "" : ", ") + name + (connected ? " connected" : " disconnected");
    const bool wanted = desc.connector.empty() ? connected
                                               : (desc.connector == name || desc.connector == std::to_string(i));
    if (wanted) {
      if (!connected) {
        *why = "connector " + name + " is not connected";
        drmModeFreeConnector(c);
        drmModeFreeResources(res);
        return false;
      }
      chosen = c;
    } else {
      drmModeFreeConnector(c);
    }
  }
  if (!chosen) {
    *why = (desc.connector.empty() ? std::string("no connected connector")
                                   : "no connector '" + desc.connector + "'") +
           " (connectors: " + (seen.empty() ? "none" : seen) + ")";
    drmModeFreeResources(res);
    return false;
  }
  // The mode: as asked, else the preferred one, else the first.
  int w = 0, h = 0, r = 0;
  const drmModeModeInfo* mode = nullptr;
  if (!desc.mode.empty()) {
    if (!parseMode(desc.mode, &w, &h, &r)) {
      *why = "mode '" + desc.mode + "' is not WxH or WxH@Hz";
      drmModeFreeConnector(chosen);
      drmModeFreeResources(res);
      return false;
    }
    for (int i = 0; i < chosen->count_modes && !mode; ++i) {
      const drmModeModeInfo& m = chosen->modes[i];
      if (m.hdisplay == w && m.vdisplay == h && (r == 0 || int(m.vrefresh) == r)) mode = &m;
    }
    if (!mode) {
      std::string modes;
      for (int i = 0; i < chosen->count_modes && i < 8; ++i) modes += (i ? ", " : "") + modeName(chosen->modes[i]);
      *why = connectorName(chosen) + " has no mode " + desc.mode + " (modes: " + modes +
             (chosen->count_modes > 8 ? ", ..." : "") + ")";
      drmModeFreeConnector(chosen);
      drmModeFreeResources(res);
      return false;
    }
  } else {
    for (int i = 0; i < chosen->count_modes && !mode; ++i)
      if (chosen->modes[i].type & DRM_MODE_TYPE_PREFERRED) mode = &chosen->modes[i];
    if (!mode) mode = &chosen->modes[0];
  }
  // The CRTC: the connector's current one, else any its encoders can drive.
  uint32_t crtc = 0;
  if (drmModeEncoder* e = chosen->encoder_id ? drmModeGetEncoder(fd, chosen->encoder_id) : nullptr) {
    crtc = e->crtc_id;
    drmModeFreeEncoder(e);
  }
  for (int i = 0; i < chosen->count_encoders && !crtc; ++i) {
    drmModeEncoder* e = drmModeGetEncoder(fd, chosen->encoders[i]);
    if (!e) continue;
    for (int j = 0; j < res->count_crtcs && !crtc; ++j)
      if (e->possible_crtcs & (1u << j)) crtc = res->crtcs[j];
    drmModeFreeEncoder(e);
  }
  drmModeFreeResources(res);
  if (!crtc) {
    *why = "no CRTC can drive " + connectorName(chosen);
    drmModeFreeConnector(chosen);
    return false;
  }
  out->connector = chosen;
  out->mode = *mode;
  out->crtc = crtc;
  return true;
}

Result<KmsOutput> openOutput(const DisplayDesc& desc) {
  std::vector<std::string> devices;
  if (!desc.device.empty()) {
    devices.push_back(desc.device);
  } else {
    for (int i = 0; i < 16; ++i) {
      const std::string p = "/dev/dri/card" + std::to_string(i);
      if (access(p.c_str(), F_OK) == 0) devices.push_back(p);
    }
    if (devices.empty()) return platformError("KMS: no DRM device (/dev/dri/card* does not exist)");
  }
  std::string why;
  for (const std::string& dev : devices) {
    const int fd = open(dev.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) {
      why += (why.empty() ? "" : "; ") + dev + ": " + std::strerror(errno);
      continue;
    }
    KmsOutput out;
    std::string w;
    if (chooseOutput(fd, desc, &out, &w)) {
      out.fd = fd;
      out.device = dev;
      return out;
    }
    close(fd);
    why += (why.empty() ? "" : "; ") + dev + ": " + w;
  }
  return platformError("KMS: " + why);
}

class KmsDisplay final : public EglWindowDisplay {
 public:
  KmsDisplay(EGLDisplay dpy, KmsOutput out, gbm_device* gbm)
      : EglWindowDisplay(dpy, "kms"), out_(std::move(out)), gbm_(gbm) {
    const int fd = out_.fd;
    native_owner_ = std::shared_ptr<void>(gbm, [fd](void* p) {
      gbm_device_destroy(static_cast<gbm_device*>(p));
      close(fd);
    });
    width_ = out_.mode.hdisplay;
    height_ = out_.mode.vdisplay;
  }

  ~KmsDisplay() override {
    waitFlip(1000);
    // Give the screen back as it was: the console, or whatever was shown.
    if (saved_) {
      if (saved_->mode_valid)
        drmModeSetCrtc(out_.fd, saved_->crtc_id, saved_->buffer_id, saved_->x, saved_->y,
                       &out_.connector->connector_id, 1, &saved_->mode);
      else
        drmModeSetCrtc(out_.fd, saved_->crtc_id, 0, 0, 0, nullptr, 0, nullptr);
      drmModeFreeCrtc(saved_);
    }
    destroySurface();
    if (shown_) gbm_surface_release_buffer(gs_, shown_);
    if (gs_) gbm_surface_destroy(gs_);
    if (out_.connector) drmModeFreeConnector(out_.connector);
  }

  Status init(const DisplayDesc& desc) {
    saved_ = drmModeGetCrtc(out_.fd, out_.crtc);
    gs_ = gbm_surface_create(gbm_, static_cast<uint32_t>(width_), static_cast<uint32_t>(height_),
                             GBM_FORMAT_XRGB8888, GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
    if (!gs_) return platformError("KMS: gbm_surface_create " + modeName(out_.mode) + " XRGB8888 failed");
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_WINDOW_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                              EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                              EGL_DEPTH_SIZE, 16, EGL_NONE};
    if (Status s = chooseConfig(attribs, GBM_FORMAT_XRGB8888, "kms"); !s) return s;
    if (Status s = createContext(); !s) return s;
    if (Status s = makeWindowSurface(gs_, desc.swap_interval); !s) return s;
    probe();
    return {};
  }

  Backend backend() const override { return Backend::kms; }
  double refreshHz() const override { return out_.mode.vrefresh; }
  std::string outputName() const override {
    return connectorName(out_.connector) + " " + modeName(out_.mode) + " on " + out_.device;
  }

  Status swapBuffers() override {
    if (Status s = swapEgl(); !s) return s;
    gbm_bo* bo = gbm_surface_lock_front_buffer(gs_);
    if (!bo) return platformError("KMS: gbm_surface_lock_front_buffer failed");
    auto fb = framebufferOf(bo);
    if (!fb) {
      gbm_surface_release_buffer(gs_, bo);
      return fb.error();
    }
    if (!shown_) {
      // The first frame sets the mode; later ones flip.
      if (drmModeSetCrtc(out_.fd, out_.crtc, *fb, 0, 0, &out_.connector->connector_id, 1, &out_.mode) != 0) {
        gbm_surface_release_buffer(gs_, bo);
        return platformError("KMS: drmModeSetCrtc " + modeName(out_.mode) + " on " +
                             connectorName(out_.connector) + " failed (" + std::strerror(errno) + ")");
      }
      ++presented_;
    } else {
      if (drmModePageFlip(out_.fd, out_.crtc, *fb, DRM_MODE_PAGE_FLIP_EVENT, this) != 0) {
        gbm_surface_release_buffer(gs_, bo);
        return platformError(std::string("KMS: drmModePageFlip failed (") + std::strerror(errno) + ")");
      }
      flip_pending_ = true;
      // The flip completes at vertical blank: waiting for it paces frames.
      // At interval 0 the next frame is drawn meanwhile, into the third buffer.
      if (!waitFlip(2000)) return platformError("KMS: no page-flip event within 2 s");
    }
    if (shown_) gbm_surface_release_buffer(gs_, shown_);
    shown_ = bo;
    return {};
  }

 private:
  static void destroyFb(gbm_bo*, void* data) {
    auto* fb = static_cast<std::pair<int, uint32_t>*>(data);
    drmModeRmFB(fb->first, fb->second);
    delete fb;
  }

  // The DRM framebuffer of a buffer object, made once (GBM recycles them).
  Result<uint32_t> framebufferOf(gbm_bo* bo) {
    if (auto* fb = static_cast<std::pair<int, uint32_t>*>(gbm_bo_get_user_data(bo))) return fb->second;
    uint32_t id = 0;
    if (drmModeAddFB(out_.fd, gbm_bo_get_width(bo), gbm_bo_get_height(bo), 24, 32, gbm_bo_get_stride(bo),
                     gbm_bo_get_handle(bo).u32, &id) != 0)
      return platformError(std::string("KMS: drmModeAddFB failed (") + std::strerror(errno) + ")");
    gbm_bo_set_user_data(bo, new std::pair<int, uint32_t>(out_.fd, id), destroyFb);
    return id;
  }

  static void flipDone(int, unsigned, unsigned, unsigned, void* data) {
    auto* self = static_cast<KmsDisplay*>(data);
    self->flip_pending_ = false;
    ++self->presented_;
  }

  // Handles DRM events until the pending flip completes or `ms` pass.
  bool waitFlip(int ms) {
    drmEventContext ev{};
    ev.version = 2;
    ev.page_flip_handler = flipDone;
    while (flip_pending_) {
      pollfd p{out_.fd, POLLIN, 0};
      const int r = poll(&p, 1, ms);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      drmHandleEvent(out_.fd, &ev);
    }
    return true;
  }

  KmsOutput out_;
  gbm_device* gbm_ = nullptr;
  gbm_surface* gs_ = nullptr;
  gbm_bo* shown_ = nullptr;  // on screen now; released when the next is
  drmModeCrtc* saved_ = nullptr;
  bool flip_pending_ = false;
};

}  // namespace

Result<std::unique_ptr<Display>> createKmsDisplay(const DisplayDesc& desc) {
  auto out = openOutput(desc);
  if (!out) return out.error();
  gbm_device* gbm = gbm_create_device(out->fd);
  if (!gbm) {
    const std::string dev = out->device;
    drmModeFreeConnector(out->connector);
    close(out->fd);
    return platformError("KMS: gbm_create_device on " + dev + " failed");
  }
  auto dpy = openEglDisplay(EGL_PLATFORM_GBM_KHR, gbm, "EGL_KHR_platform_gbm", "kms");
  if (!dpy) {
    gbm_device_destroy(gbm);
    drmModeFreeConnector(out->connector);
    close(out->fd);
    return dpy.error();
  }
  auto display = std::make_unique<KmsDisplay>(*dpy, std::move(out.value()), gbm);
  if (Status s = display->init(desc); !s) return s.error();
  return Result<std::unique_ptr<Display>>(std::move(display));
}

}  // namespace lucent
