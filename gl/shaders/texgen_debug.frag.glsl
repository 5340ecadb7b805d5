#version 100
// Writes the emulated texgen coordinates as colour, for the GL test that
// holds lightmap.vert.glsl to OpenGL's object-linear definition.
precision mediump float;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_st;

void main() {
  gl_FragColor = vec4(v_st, 0.0, 1.0);
}
