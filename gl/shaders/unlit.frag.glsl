#version 100
// Albedo only: the floor no lit method can beat.
#include "float_precision.inc.glsl"
uniform vec3 u_base_color;
#ifdef ALBEDO_SCALE
uniform float u_albedo_scale;  // accumulate's final multiply undoes its headroom
#endif
uniform sampler2D u_texture;
varying vec3 v_world;
varying vec3 v_normal;
varying vec2 v_uv;

void main() {
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
#ifdef ALBEDO_SCALE
  albedo *= u_albedo_scale;
#endif
  gl_FragColor = vec4(albedo, 1.0);
}
