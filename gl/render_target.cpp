#include "gl/render_target.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "platform/environment.hpp"
#include "platform/gl_alloc.hpp"
#include "platform/gl_label.hpp"

namespace lucent::render {

Result<RenderTarget> RenderTarget::create(Display& display, int width, int height) {
  const Limits& l = display.caps().limits;
  const int maxSize = std::min({l.max_renderbuffer_size, l.max_texture_size,
                                l.max_viewport_dims[0], l.max_viewport_dims[1]});
  if (width < 1 || height < 1 || width > maxSize || height > maxSize)
    return platformError("size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is outside this device's limits (1.." + std::to_string(maxSize) + ")");
  RenderTarget t;
  t.width_ = width;
  t.height_ = height;
  if (!switchOn("LUCENT_FORCE_PBUFFER")) {
    t.color_ = genTexture();
    glBindTexture(GL_TEXTURE_2D, t.color_.id());
    labelGlObject(GlObject::texture, t.color_.id(), "frame colour");
    // NPOT is fine here: no mipmaps and CLAMP_TO_EDGE (GLES 2.0 section 3.8.2).
    setTextureSampling(GL_NEAREST, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindTexture(GL_TEXTURE_2D, 0);
    t.depth_ = genRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth_.id());
    labelGlObject(GlObject::renderbuffer, t.depth_.id(), "frame depth");
    // 24-bit depth where OES_depth24 allows: walls meeting a floor z-fight at 16.
    t.depth_bits_ = display.caps().oes_depth24 ? 24 : 16;
    glRenderbufferStorage(GL_RENDERBUFFER,
                          t.depth_bits_ == 24 ? GL_DEPTH_COMPONENT24_OES : GL_DEPTH_COMPONENT16,
                          width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    t.fbo_ = genFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo_.id());
    labelGlObject(GlObject::framebuffer, t.fbo_.id(), "frame");
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color_.id(), 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_.id());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    // Incomplete, or out of memory for it: the pbuffer below instead.
    if (const GLenum e = allocationError(GlAlloc::frame); status == GL_FRAMEBUFFER_COMPLETE && e == GL_NO_ERROR)
      return t;
    t.fbo_failed_ = true;
    t.fbo_.reset();
    t.color_.reset();
    t.depth_.reset();
  }
  if (Status s = display.usePbuffer(width, height); !s) return s.error();
  GLint depth = 0;
  glGetIntegerv(GL_DEPTH_BITS, &depth);
  t.depth_bits_ = depth;
  return t;
}

std::size_t RenderTarget::bytes() const {
  return static_cast<std::size_t>(width_) * height_ * (4 + (depth_bits_ > 16 ? 4 : 2));
}

Image RenderTarget::readback(StateCache& cache) const {
  cache.bindFramebuffer(fbo_.id());
  Image img(width_, height_);
  std::vector<std::uint8_t> rows(img.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // GL's row 0 is the bottom; PNG's is the top.
  const size_t stride = static_cast<size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&img.rgba[y * stride], &rows[(height_ - 1 - y) * stride], stride);
  return img;
}

}  // namespace lucent::render
