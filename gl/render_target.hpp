#pragma once
// The frame target: an FBO of the requested size (RGBA8 texture + depth
// renderbuffer), or, when the driver cannot complete one, a pbuffer of that
// size made current on the display. LUCENT_FORCE_PBUFFER=1 takes the fallback
// on purpose so it stays tested.
#include <cstddef>

#include "platform/display.hpp"
#include "platform/result.hpp"
#include "gl/gl_object.hpp"
#include "model/image.hpp"
#include "gl/state_cache.hpp"

namespace lucent::render {

class RenderTarget {
 public:
  static Result<RenderTarget> create(Display& display, int width, int height);

  GLuint framebuffer() const { return fbo_.id(); }  // 0 when on the pbuffer
  GLuint colorTexture() const { return color_.id(); }  // 0 when on the pbuffer
  int width() const { return width_; }
  int height() const { return height_; }
  bool usesPbuffer() const { return !fbo_; }
  // The FBO could not be made (incomplete or GL_OUT_OF_MEMORY): on the pbuffer.
  bool fboFailed() const { return fbo_failed_; }
  int depthBits() const { return depth_bits_; }
  GLuint depthRenderbuffer() const { return depth_.id(); }
  std::size_t bytes() const;  // colour + depth storage

  // Reads the colour buffer, top row first.
  Image readback(StateCache& cache) const;

 private:
  Framebuffer fbo_;
  Texture color_;
  Renderbuffer depth_;
  int width_ = 0;
  int height_ = 0;
  int depth_bits_ = 0;
  bool fbo_failed_ = false;
};

}  // namespace lucent::render
