// The state cache skips redundant GL calls and counts what a frame costs.
#include <gtest/gtest.h>

#include "gl/gl_object.hpp"
#include "gl/state_cache.hpp"
#include "support/gl_fixture.hpp"

namespace {

using namespace lucent::render;
using lucent::test::GlTest;

class StateCacheTest : public GlTest {};

TEST_F(StateCacheTest, CountsOnlyRealChanges) {
  StateCache cache;
  cache.reset();
  Texture a = genTexture(), b = genTexture();
  cache.bindTexture(0, a.id());
  cache.bindTexture(0, a.id());
  cache.bindTexture(1, a.id());
  cache.bindTexture(0, b.id());
  EXPECT_EQ(cache.counters().texture_binds, 3u);
  GLint bound = 0;
  glActiveTexture(GL_TEXTURE0);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &bound);
  EXPECT_EQ(static_cast<GLuint>(bound), b.id());

  cache.setBlend({true, GL_ZERO, GL_SRC_COLOR});
  cache.setBlend({true, GL_ZERO, GL_SRC_COLOR});
  EXPECT_TRUE(glIsEnabled(GL_BLEND));
  GLint dst = 0;
  glGetIntegerv(GL_BLEND_DST_RGB, &dst);
  EXPECT_EQ(dst, GL_SRC_COLOR);
  cache.setDepth({true, GL_EQUAL, false});
  GLboolean mask = GL_TRUE;
  glGetBooleanv(GL_DEPTH_WRITEMASK, &mask);
  EXPECT_EQ(mask, GL_FALSE);
  const auto changes = cache.counters().state_changes;
  cache.setDepth({true, GL_EQUAL, false});
  EXPECT_EQ(cache.counters().state_changes, changes);
  EXPECT_FALSE(glIsEnabled(GL_DITHER));
  cache.reset();
  EXPECT_FALSE(glIsEnabled(GL_BLEND));
}

TEST_F(StateCacheTest, RecordsDrawsIntoTheFrameTarget) {
  StateCache cache;
  cache.reset();
  // A complete 4x4 FBO as the frame target (surfaceless has no framebuffer 0).
  Texture color = genTexture();
  glBindTexture(GL_TEXTURE_2D, color.id());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindTexture(GL_TEXTURE_2D, 0);
  Framebuffer fbo = genFramebuffer();
  cache.bindFramebuffer(fbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color.id(), 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  cache.setFrameTarget(fbo.id());
  Buffer vb = genBuffer();
  cache.bindArrayBuffer(vb.id());
  const float tri[] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
  glBufferData(GL_ARRAY_BUFFER, sizeof tri, tri, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  cache.setRecording(true);
  // No program bound: nothing is drawn, but the call is legal and counted.
  cache.drawArrays(GL_TRIANGLES, 0, 3);
  cache.setRecording(false);
  cache.drawArrays(GL_TRIANGLES, 0, 3);
  EXPECT_EQ(cache.counters().draw_calls, 2u);
  EXPECT_EQ(cache.counters().passes, 2u);
  ASSERT_EQ(cache.recorded().size(), 1u);
  EXPECT_EQ(cache.recorded()[0].buffer, vb.id());
  EXPECT_EQ(cache.recorded()[0].count, 3);
  // Draws elsewhere (a merge target, say) are draws but not passes.
  cache.setFrameTarget(0);
  cache.drawArrays(GL_TRIANGLES, 0, 3);
  EXPECT_EQ(cache.counters().draw_calls, 3u);
  EXPECT_EQ(cache.counters().passes, 2u);
  glDisableVertexAttribArray(0);
  cache.reset();
}

TEST_F(StateCacheTest, NamesAreMoveOnlyAndFreed) {
  Texture t = genTexture();
  const GLuint id = t.id();
  glBindTexture(GL_TEXTURE_2D, id);  // a bound name becomes a texture object
  glBindTexture(GL_TEXTURE_2D, 0);
  EXPECT_TRUE(glIsTexture(id));
  Texture moved = std::move(t);
  EXPECT_EQ(t.id(), 0u);
  EXPECT_EQ(moved.id(), id);
  moved.reset();
  EXPECT_FALSE(glIsTexture(id));
}

}  // namespace
