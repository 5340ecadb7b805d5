#include "platform/gl_ext.hpp"

#include <EGL/egl.h>

#include "platform/caps.hpp"

namespace lucent {

namespace {
template <class F>
F load(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}
}  // namespace

GlExt loadGlExt(const Caps& caps) {
  GlExt ext;
  if (caps.khr_debug) {
    ext.debugMessageCallback = load<PFNGLDEBUGMESSAGECALLBACKKHRPROC>("glDebugMessageCallbackKHR");
    ext.debugMessageControl = load<PFNGLDEBUGMESSAGECONTROLKHRPROC>("glDebugMessageControlKHR");
    ext.getDebugMessageLog = load<PFNGLGETDEBUGMESSAGELOGKHRPROC>("glGetDebugMessageLogKHR");
    ext.objectLabel = load<PFNGLOBJECTLABELKHRPROC>("glObjectLabelKHR");
    ext.pushDebugGroup = load<PFNGLPUSHDEBUGGROUPKHRPROC>("glPushDebugGroupKHR");
    ext.popDebugGroup = load<PFNGLPOPDEBUGGROUPKHRPROC>("glPopDebugGroupKHR");
  }
  if (caps.hasExtension("GL_EXT_debug_label")) ext.labelObject = load<PFNGLLABELOBJECTEXTPROC>("glLabelObjectEXT");
  if (caps.hasExtension("GL_EXT_debug_marker")) {
    ext.pushGroupMarker = load<PFNGLPUSHGROUPMARKEREXTPROC>("glPushGroupMarkerEXT");
    ext.popGroupMarker = load<PFNGLPOPGROUPMARKEREXTPROC>("glPopGroupMarkerEXT");
  }
  if (caps.hasExtension("GL_EXT_discard_framebuffer")) {
    ext.discardFramebuffer = load<PFNGLDISCARDFRAMEBUFFEREXTPROC>("glDiscardFramebufferEXT");
  }
  // The two have the same signature and status values.
  if (caps.hasExtension("GL_KHR_robustness"))
    ext.getGraphicsResetStatus = load<PFNGLGETGRAPHICSRESETSTATUSKHRPROC>("glGetGraphicsResetStatusKHR");
  else if (caps.hasExtension("GL_EXT_robustness"))
    ext.getGraphicsResetStatus = load<PFNGLGETGRAPHICSRESETSTATUSKHRPROC>("glGetGraphicsResetStatusEXT");
  if (caps.hasExtension("GL_OES_texture_3D")) ext.texImage3D = load<PFNGLTEXIMAGE3DOESPROC>("glTexImage3DOES");
  return ext;
}

}  // namespace lucent
