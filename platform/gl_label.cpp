#include "platform/gl_label.hpp"

#include "platform/gl_ext.hpp"

namespace lucent {

namespace {

// The entry points of the last context made current (their pointers only).
GlExt gLabels;

// KHR_debug's identifiers, then EXT_debug_label's, per kind.
GLenum khrKind(GlObject k) {
  switch (k) {
    case GlObject::texture: return GL_TEXTURE;
    case GlObject::buffer: return GL_BUFFER_KHR;
    case GlObject::program: return GL_PROGRAM_KHR;
    case GlObject::framebuffer: return GL_FRAMEBUFFER;
    case GlObject::renderbuffer: return GL_RENDERBUFFER;
  }
  return GL_NONE;
}
GLenum extKind(GlObject k) {
  switch (k) {
    case GlObject::texture: return GL_TEXTURE;
    case GlObject::buffer: return GL_BUFFER_OBJECT_EXT;
    case GlObject::program: return GL_PROGRAM_OBJECT_EXT;
    case GlObject::framebuffer: return GL_FRAMEBUFFER;
    case GlObject::renderbuffer: return GL_RENDERBUFFER;
  }
  return GL_NONE;
}

}  // namespace

void setGlLabels(const GlExt& ext) { gLabels = ext; }

bool glLabelsOn() { return gLabels.objectLabel || gLabels.labelObject; }
bool glGroupsOn() {
  return (gLabels.pushDebugGroup && gLabels.popDebugGroup) || (gLabels.pushGroupMarker && gLabels.popGroupMarker);
}

void labelGlObject(GlObject kind, GLuint id, const std::string& name) {
  if (id == 0) return;
  if (gLabels.objectLabel)
    gLabels.objectLabel(khrKind(kind), id, GLsizei(name.size()), name.c_str());
  else if (gLabels.labelObject)
    gLabels.labelObject(extKind(kind), id, GLsizei(name.size()), name.c_str());
}

GlGroup::GlGroup(const std::string& name) {
  if (gLabels.pushDebugGroup && gLabels.popDebugGroup) {
    gLabels.pushDebugGroup(GL_DEBUG_SOURCE_APPLICATION_KHR, 0, GLsizei(name.size()), name.c_str());
    pushed_ = true;
  } else if (gLabels.pushGroupMarker && gLabels.popGroupMarker) {
    gLabels.pushGroupMarker(GLsizei(name.size()), name.c_str());
    pushed_ = true;
  }
}

GlGroup::~GlGroup() {
  if (!pushed_) return;
  if (gLabels.popDebugGroup)
    gLabels.popDebugGroup();
  else if (gLabels.popGroupMarker)
    gLabels.popGroupMarker();
}

}  // namespace lucent
