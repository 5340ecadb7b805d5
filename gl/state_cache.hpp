#pragma once
// The one state cache (Filament's OpenGLContext, bgfx's state flags): every
// bind, enable, blend and depth change and every draw goes through it, so
// redundant GL calls are skipped and the costs of a frame are counted.
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "platform/gl.hpp"

namespace lucent::render {

struct DrawCounters {
  std::uint64_t draw_calls = 0;
  std::uint64_t passes = 0;  // draws into the frame target
  std::uint64_t program_changes = 0;
  std::uint64_t texture_binds = 0;
  std::uint64_t state_changes = 0;  // blend, depth, cull, enable changes
};

// A draw as recorded for replay (fragment counting): the vertex range of a
// buffer in the renderer's one vertex layout.
// A scissor box in window pixels; disabled draws the whole viewport.
struct ScissorState {
  bool enabled = false;
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const ScissorState&) const = default;
};

struct RecordedDraw {
  GLuint buffer = 0;
  GLenum mode = GL_TRIANGLES;
  GLint first = 0;
  GLsizei count = 0;
  int fetches = 0;  // texture lookups per fragment of the program drawn with
  ScissorState scissor;
  // Vertices of a piece that covers a pixel at most once (0: the whole
  // draw): a batch's quads overlap one another in one draw.
  GLsizei piece = 0;
};

struct BlendState {
  bool enabled = false;
  GLenum src = GL_ONE;
  GLenum dst = GL_ZERO;
  bool operator==(const BlendState&) const = default;
};

struct DepthState {
  bool test = false;
  GLenum func = GL_LESS;
  bool write = true;
  bool operator==(const DepthState&) const = default;
};

class StateCache {
 public:
  static constexpr int kMaxUnits = 8;  // GLES2's guaranteed texture units

  // Puts GL into the cache's known state (dither off, depth/blend off).
  void reset();

  void useProgram(GLuint program);
  void bindTexture(int unit, GLuint texture);
  // Binds a name just made by glGen*. GL may hand out a deleted name again,
  // and deleting a bound name unbinds it without the cache knowing: a fresh
  // name is bound whatever the cache believes, and no other unit is taken
  // to hold it.
  void bindNewTexture(int unit, GLuint texture);
  // GL_TEXTURE_3D_OES (falloff volumes), a binding of its own per unit.
  void bindTexture3D(int unit, GLuint texture);
  void bindNewTexture3D(int unit, GLuint texture);
  void bindNewFramebuffer(GLuint framebuffer);
  void bindArrayBuffer(GLuint buffer);
  void bindFramebuffer(GLuint framebuffer);
  void setFrameTarget(GLuint framebuffer) { frame_target_ = framebuffer; }
  // Buffers besides the frame whose draws are passes of the frame (light
  // buffers: a sum, and a group's sum).
  void setLightTarget(GLuint framebuffer, GLuint group = ~0u) { light_target_ = framebuffer, group_target_ = group; }
  void viewport(int x, int y, int w, int h);
  void setBlend(const BlendState& b);
  void setDepth(const DepthState& d);
  void setCull(bool enabled);
  void setScissor(const ScissorState& s);
  const ScissorState& scissor() const { return scissor_; }

  // `piece`: see RecordedDraw (the fragment count replays such a draw piece by piece).
  void drawArrays(GLenum mode, GLint first, GLsizei count, GLsizei piece = 0);

  const DrawCounters& counters() const { return counters_; }
  void resetCounters() { counters_ = {}; }
  void setCounters(const DrawCounters& c) { counters_ = c; }

  // When recording, draws are appended (capacity is kept across frames).
  void setRecording(bool on) { recording_ = on; }
  bool recording() const { return recording_; }
  void clearRecording() { recorded_.clear(); }
  const std::vector<RecordedDraw>& recorded() const { return recorded_; }

  // Texture lookups per fragment of a program, for the recorded draws.
  void setProgramFetches(GLuint program, int fetches) { fetches_[program] = fetches; }
  // A program's name, for the debug group of each pass drawn with it
  // (platform/gl_label.hpp; kept only where groups are on).
  void setProgramName(GLuint program, std::string name) { names_[program] = std::move(name); }

  GLuint program() const { return program_; }
  GLuint arrayBuffer() const { return array_buffer_; }

 private:
  // One unit's binding of `target`, skipped when `bound` already holds it.
  void bindTarget(GLenum target, std::array<GLuint, kMaxUnits>& bound, int unit, GLuint texture);
  DrawCounters counters_;
  GLuint program_ = 0;
  int active_unit_ = 0;
  std::array<GLuint, kMaxUnits> textures_{};
  std::array<GLuint, kMaxUnits> textures_3d_{};
  GLuint array_buffer_ = 0;
  GLuint framebuffer_ = 0;
  GLuint frame_target_ = 0;
  GLuint light_target_ = ~0u;
  GLuint group_target_ = ~0u;
  std::array<int, 4> viewport_{-1, -1, -1, -1};
  BlendState blend_;
  DepthState depth_;
  bool cull_ = false;
  ScissorState scissor_;
  bool recording_ = false;
  std::vector<RecordedDraw> recorded_;
  std::unordered_map<GLuint, int> fetches_;
  std::unordered_map<GLuint, std::string> names_;
  std::string group_name_;  // drawArrays' debug group, built in place
};

}  // namespace lucent::render
