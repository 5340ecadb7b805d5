#include "gl/state_cache.hpp"

#include <optional>
#include <string>

#include "platform/gl_label.hpp"

namespace lucent::render {

void StateCache::reset() {
  glDisable(GL_DITHER);  // determinism: tests compare exact levels
  glDisable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ZERO);
  glDisable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glUseProgram(0);
  for (int u = kMaxUnits - 1; u >= 0; --u) {
    glActiveTexture(GL_TEXTURE0 + u);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  program_ = 0;
  active_unit_ = 0;
  textures_.fill(0);
  textures_3d_.fill(~0u);  // not touched here (GL_TEXTURE_3D_OES may not exist): unknown
  array_buffer_ = 0;
  framebuffer_ = 0;
  viewport_ = {-1, -1, -1, -1};
  blend_ = {};
  depth_ = {};
  cull_ = false;
  scissor_ = {false, -1, -1, -1, -1};  // GL's box is unknown: the first enable sets it
}

void StateCache::useProgram(GLuint program) {
  if (program == program_) return;
  glUseProgram(program);
  program_ = program;
  ++counters_.program_changes;
}

void StateCache::bindTarget(GLenum target, std::array<GLuint, kMaxUnits>& bound, int unit, GLuint texture) {
  if (bound[unit] == texture) return;
  if (active_unit_ != unit) {
    glActiveTexture(GL_TEXTURE0 + unit);
    active_unit_ = unit;
  }
  glBindTexture(target, texture);
  bound[unit] = texture;
  ++counters_.texture_binds;
}

void StateCache::bindTexture(int unit, GLuint texture) { bindTarget(GL_TEXTURE_2D, textures_, unit, texture); }

void StateCache::bindTexture3D(int unit, GLuint texture) {
  bindTarget(GL_TEXTURE_3D_OES, textures_3d_, unit, texture);
}

void StateCache::bindNewTexture3D(int unit, GLuint texture) {
  for (GLuint& t : textures_3d_)
    if (t == texture) t = ~0u;
  bindTexture3D(unit, texture);
}

void StateCache::bindNewTexture(int unit, GLuint texture) {
  for (GLuint& t : textures_)
    if (t == texture) t = ~0u;  // stale: whatever GL has there now
  bindTexture(unit, texture);
}

void StateCache::bindNewFramebuffer(GLuint framebuffer) {
  framebuffer_ = ~0u;
  bindFramebuffer(framebuffer);
}

void StateCache::bindArrayBuffer(GLuint buffer) {
  if (buffer == array_buffer_) return;
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  array_buffer_ = buffer;
}

void StateCache::bindFramebuffer(GLuint framebuffer) {
  if (framebuffer == framebuffer_) return;
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  framebuffer_ = framebuffer;
}

void StateCache::viewport(int x, int y, int w, int h) {
  const std::array<int, 4> v{x, y, w, h};
  if (v == viewport_) return;
  glViewport(x, y, w, h);
  viewport_ = v;
}

void StateCache::setBlend(const BlendState& b) {
  if (b.enabled != blend_.enabled) {
    b.enabled ? glEnable(GL_BLEND) : glDisable(GL_BLEND);
    ++counters_.state_changes;
  }
  if (b.enabled && (b.src != blend_.src || b.dst != blend_.dst)) {
    glBlendFunc(b.src, b.dst);
    ++counters_.state_changes;
    blend_.src = b.src;
    blend_.dst = b.dst;
  }
  blend_.enabled = b.enabled;
}

void StateCache::setDepth(const DepthState& d) {
  if (d.test != depth_.test) {
    d.test ? glEnable(GL_DEPTH_TEST) : glDisable(GL_DEPTH_TEST);
    ++counters_.state_changes;
  }
  if (d.func != depth_.func) {
    glDepthFunc(d.func);
    ++counters_.state_changes;
  }
  if (d.write != depth_.write) {
    glDepthMask(d.write ? GL_TRUE : GL_FALSE);
    ++counters_.state_changes;
  }
  depth_ = d;
}

void StateCache::setCull(bool enabled) {
  if (enabled == cull_) return;
  enabled ? glEnable(GL_CULL_FACE) : glDisable(GL_CULL_FACE);
  cull_ = enabled;
  ++counters_.state_changes;
}

void StateCache::setScissor(const ScissorState& s) {
  if (s.enabled != scissor_.enabled) {
    s.enabled ? glEnable(GL_SCISSOR_TEST) : glDisable(GL_SCISSOR_TEST);
    ++counters_.state_changes;
  }
  if (s.enabled && (s.x != scissor_.x || s.y != scissor_.y || s.width != scissor_.width || s.height != scissor_.height)) {
    glScissor(s.x, s.y, s.width, s.height);
    ++counters_.state_changes;
    scissor_ = s;
  }
  scissor_.enabled = s.enabled;
}

void StateCache::drawArrays(GLenum mode, GLint first, GLsizei count, GLsizei piece) {
  const bool pass = framebuffer_ == frame_target_ || framebuffer_ == light_target_ || framebuffer_ == group_target_;
  // Each pass in a debug group of its own, named by its number and program
  // (docs/architecture.md, "Debug names"); no GL call where groups are off.
  // The name is built in a buffer kept from draw to draw.
  std::optional<GlGroup> group;
  if (pass && glGroupsOn()) {
    const auto it = names_.find(program_);
    group_name_.assign("pass ").append(std::to_string(counters_.passes + 1)).append(": ");
    if (it != names_.end())
      group_name_.append(it->second);
    else
      group_name_.append("program ").append(std::to_string(program_));
    group.emplace(group_name_);
  }
  glDrawArrays(mode, first, count);
  group.reset();
  ++counters_.draw_calls;
  if (pass) ++counters_.passes;
  if (recording_) {
    const auto it = fetches_.find(program_);
    recorded_.push_back({array_buffer_, mode, first, count, it == fetches_.end() ? 0 : it->second, scissor_, piece});
  }
}

}  // namespace lucent::render
