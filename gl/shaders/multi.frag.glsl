#version 100
// `multi`: albedo * (ambient + the sum of LIGHT_COUNT map fetches), summed in
// the shader (one 8-bit rounding for all of them). LIGHT_COUNT 0 is the
// ambient base pass. Maps are stored as quadrants, read at |s|, |t|
// (lighting/light_math.hpp). One sampler per light, unrolled: indexing a sampler
// array, even by a loop index, is what drivers handle worst.
#ifndef SPOT_COUNT
#define SPOT_COUNT 0
#endif
precision mediump float;
uniform vec3 u_ambient;  // the base pass only; 0 on light passes
uniform vec3 u_base_color;
uniform sampler2D u_texture;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_uv;
#if LIGHT_COUNT > 0
#define PAIRS ((LIGHT_COUNT + 1) / 2)
uniform vec3 u_colors[LIGHT_COUNT];  // c / D0 per light, times its fade
varying BEST_PRECISION vec4 v_st[PAIRS];
#endif
#include "spot.inc.glsl"
#if LIGHT_COUNT > 0
uniform sampler2D u_map0;
#endif
#if LIGHT_COUNT > 1
uniform sampler2D u_map1;
#endif
#if LIGHT_COUNT > 2
uniform sampler2D u_map2;
#endif
#if LIGHT_COUNT > 3
uniform sampler2D u_map3;
#endif
#if LIGHT_COUNT > 4
uniform sampler2D u_map4;
#endif
#if LIGHT_COUNT > 5
uniform sampler2D u_map5;
#endif
#if LIGHT_COUNT > 6
uniform sampler2D u_map6;
#endif

void main() {
  vec3 e = u_ambient;
#if LIGHT_COUNT > 0
  e += u_colors[0] * (texture2D(u_map0, abs(v_st[0].xy)).r * SPOT0);
#endif
#if LIGHT_COUNT > 1
  e += u_colors[1] * (texture2D(u_map1, abs(v_st[0].zw)).r * SPOT1);
#endif
#if LIGHT_COUNT > 2
  e += u_colors[2] * (texture2D(u_map2, abs(v_st[1].xy)).r * SPOT2);
#endif
#if LIGHT_COUNT > 3
  e += u_colors[3] * texture2D(u_map3, abs(v_st[1].zw)).r;
#endif
#if LIGHT_COUNT > 4
  e += u_colors[4] * texture2D(u_map4, abs(v_st[2].xy)).r;
#endif
#if LIGHT_COUNT > 5
  e += u_colors[5] * texture2D(u_map5, abs(v_st[2].zw)).r;
#endif
#if LIGHT_COUNT > 6
  e += u_colors[6] * texture2D(u_map6, abs(v_st[3].xy)).r;
#endif
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  gl_FragColor = vec4(albedo * e, 1.0);
}
