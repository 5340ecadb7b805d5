// The fragment stage's best precision, for the varyings that carry
// coordinates (uv, map and cookie coordinates): highp where the device has
// it in fragment shaders (GL_FRAGMENT_PRECISION_HIGH, GLSL ES 1.00 section
// 4.5.4), else mediump. Included after a shader's precision statement.
#ifndef BEST_PRECISION
#ifdef GL_FRAGMENT_PRECISION_HIGH
#define BEST_PRECISION highp
#else
#define BEST_PRECISION mediump
#endif
#endif
