#pragma once
// The one place GL headers come in. GLES 2.0 only: extension entry points are
// reached through lucent::gl_ext, loaded with eglGetProcAddress behind caps.
#include <GLES2/gl2.h>
#include <GLES2/gl2ext.h>
