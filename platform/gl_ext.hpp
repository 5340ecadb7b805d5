#pragma once
// Extension entry points, loaded once per context with eglGetProcAddress.
// A pointer is null when its extension is missing or disabled; callers check
// Caps first.
#include "platform/gl.hpp"

namespace lucent {

struct Caps;

struct GlExt {
  // KHR_debug (GLES form, KHR-suffixed).
  PFNGLDEBUGMESSAGECALLBACKKHRPROC debugMessageCallback = nullptr;
  PFNGLDEBUGMESSAGECONTROLKHRPROC debugMessageControl = nullptr;
  PFNGLGETDEBUGMESSAGELOGKHRPROC getDebugMessageLog = nullptr;
  // KHR_debug's names and groups; EXT_debug_label and EXT_debug_marker where
  // it is missing (platform/gl_label.hpp).
  PFNGLOBJECTLABELKHRPROC objectLabel = nullptr;
  PFNGLPUSHDEBUGGROUPKHRPROC pushDebugGroup = nullptr;
  PFNGLPOPDEBUGGROUPKHRPROC popDebugGroup = nullptr;
  PFNGLLABELOBJECTEXTPROC labelObject = nullptr;
  PFNGLPUSHGROUPMARKEREXTPROC pushGroupMarker = nullptr;
  PFNGLPOPGROUPMARKEREXTPROC popGroupMarker = nullptr;
  // EXT_discard_framebuffer: lets tilers skip storing depth after a frame.
  PFNGLDISCARDFRAMEBUFFEREXTPROC discardFramebuffer = nullptr;
  // KHR_robustness (glGetGraphicsResetStatusKHR) or EXT_robustness (...EXT):
  // whether the context was lost to a GPU reset.
  PFNGLGETGRAPHICSRESETSTATUSKHRPROC getGraphicsResetStatus = nullptr;
  // OES_texture_3D: falloff volumes (render/light_shapes).
  PFNGLTEXIMAGE3DOESPROC texImage3D = nullptr;
};

// Loads the entry points of the extensions `caps` reports present.
GlExt loadGlExt(const Caps& caps);

}  // namespace lucent
