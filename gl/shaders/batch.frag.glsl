#version 100
// One light of a batch: its colour times one fetch of its map (read at |s|,
// |t|, as lightmap.frag), added into the half-float light buffer.
precision mediump float;
uniform sampler2D u_map;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_st;
varying vec3 v_color;

void main() {
  gl_FragColor = vec4(v_color * texture2D(u_map, abs(v_st)).r, 1.0);
}
