#version 100
// Fragment counting: each rasterized fragment adds exactly one 8-bit level.
#include "float_precision.inc.glsl"
varying vec3 v_world;
varying vec3 v_normal;
varying vec2 v_uv;

void main() {
  gl_FragColor = vec4(1.0 / 255.0, 0.0, 0.0, 0.0);
}
