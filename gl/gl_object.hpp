#pragma once
// Move-only owners of GL names. A destructor never fails; a zero name is
// "none". A name is deleted only while the context it was made in is
// current (platform/gl_context.hpp): one from a lost context is dropped.
#include <atomic>
#include <cstdint>
#include <utility>

#include "platform/gl.hpp"
#include "platform/gl_context.hpp"

namespace lucent::render {

// GL names lucent holds, all kinds and contexts: tests check that it returns
// to its baseline (context loss, soak).
inline std::atomic<std::int64_t> gLiveGlNames{0};

template <void (*Delete)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) : id_(id), context_(id ? currentContextToken() : 0) {
    if (id_) ++gLiveGlNames;
  }
  ~GlName() { reset(); }
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)), context_(std::exchange(o.context_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
      context_ = std::exchange(o.context_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) {
      if (context_ == currentContextToken()) Delete(id_);
      --gLiveGlNames;
    }
    id_ = 0;
    context_ = 0;
  }
  // Forgets the name without deleting it.
  GLuint release() {
    if (id_) --gLiveGlNames;
    context_ = 0;
    return std::exchange(id_, 0);
  }

 private:
  GLuint id_ = 0;
  std::uint64_t context_ = 0;
};

namespace detail {
inline void deleteBuffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void deleteTexture(GLuint id) { glDeleteTextures(1, &id); }
inline void deleteFramebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void deleteRenderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
inline void deleteShader(GLuint id) { glDeleteShader(id); }
inline void deleteProgram(GLuint id) { glDeleteProgram(id); }
}  // namespace detail

using Buffer = GlName<detail::deleteBuffer>;
using Texture = GlName<detail::deleteTexture>;
using Framebuffer = GlName<detail::deleteFramebuffer>;
using Renderbuffer = GlName<detail::deleteRenderbuffer>;
using ShaderObject = GlName<detail::deleteShader>;
using ProgramObject = GlName<detail::deleteProgram>;

inline Buffer genBuffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return Buffer(id);
}
// Filtering (min and mag alike, no mipmaps) and wrapping of the texture
// bound to the active unit.
inline void setTextureSampling(GLint filter, GLint wrap) {
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
}

inline Texture genTexture() {
  GLuint id = 0;
  glGenTextures(1, &id);
  return Texture(id);
}
inline Framebuffer genFramebuffer() {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  return Framebuffer(id);
}
inline Renderbuffer genRenderbuffer() {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  return Renderbuffer(id);
}

}  // namespace lucent::render
