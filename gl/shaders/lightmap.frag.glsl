#version 100
// One fetch of the canonical map, one multiply-add: floor + color * g. The
// map is stored as its quadrant, read at |s|, |t| (lighting/light_math.hpp).
// The framebuffer clamps the result to [0, 1].
precision mediump float;
uniform sampler2D u_map;
uniform vec3 u_color;  // c / D0 (scaled by the method)
uniform vec3 u_floor;  // modulate's floor, or accumulate's ambient
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_st;

void main() {
  gl_FragColor = vec4(u_floor + u_color * texture2D(u_map, abs(v_st)).r, 1.0);
}
