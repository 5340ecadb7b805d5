#version 100
// A spot's cookie lookup as colour, for the GL test that holds projective
// texgen and the cookie's lookup to their definitions: red is the cookie at
// (s/q, t/q) where q > 0 (its stored quadrant, read as spot.inc.glsl reads
// it), green whether q > 0.
precision mediump float;
uniform sampler2D u_cookie0;
#include "precision.inc.glsl"
varying BEST_PRECISION vec3 v_cookie[1];

void main() {
  float front = float(v_cookie[0].z > 0.0);
#ifdef GL_FRAGMENT_PRECISION_HIGH
  highp vec2 st = v_cookie[0].xy / v_cookie[0].z - 0.5;
#else
  vec2 st = v_cookie[0].xy / v_cookie[0].z - 0.5;
#endif
  gl_FragColor = vec4(texture2D(u_cookie0, abs(st) * 2.0).r * front, front, 0.0, 1.0);
}
