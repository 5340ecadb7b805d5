#version 100
// `multi`: albedo * (ambient + the sum of LIGHT_COUNT map fetches), summed in
// the shader (one 8-bit rounding for all of them). LIGHT_COUNT 0 is the
// ambient base pass. One sampler per light, unrolled: indexing a sampler
// array, even by a loop index, is what drivers handle worst.
#ifndef SPOT_COUNT
#define SPOT_COUNT 0
#endif
precision mediump float;
uniform vec3 u_ambient;  // the base pass only; 0 on light passes
uniform vec3 u_base_color;
uniform sampler2D u_texture;
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec2 v_uv;
#else
varying mediump vec2 v_uv;
#endif
#if LIGHT_COUNT > 0
#define PAIRS ((LIGHT_COUNT + 1) / 2)
uniform vec3 u_colors[LIGHT_COUNT];  // c / D0 per light, times its fade
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec4 v_st[PAIRS];
#else
varying mediump vec4 v_st[PAIRS];
#endif
#endif
// (GLSL ES 1.00 has no token pasting: one line per cookie.)
#if SPOT_COUNT > 0
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec3 v_cookie[SPOT_COUNT];
#else
varying mediump vec3 v_cookie[SPOT_COUNT];
#endif
uniform sampler2D u_cookie0;
// The spot term from a cookie: texture2DProj at (s/q, t/q), which holds
// max(0, cos)^exponent; the cone's edge, a step the texels would blur, is
// tested here exactly on the projected coordinate (it lies at radius
// COOKIE_EDGE of the cookie for every spot); q <= 0 is behind the light.
#ifdef GL_FRAGMENT_PRECISION_HIGH
float spot(sampler2D cookie, highp vec3 c) {
  highp vec2 st = c.xy / c.z - 0.5;
#else
float spot(sampler2D cookie, mediump vec3 c) {
  mediump vec2 st = c.xy / c.z - 0.5;
#endif
  return texture2DProj(cookie, c).r * float(dot(st, st) <= COOKIE_EDGE * COOKIE_EDGE) * float(c.z > 0.0);
}

#define SPOT0 spot(u_cookie0, v_cookie[0])
#else
#define SPOT0 1.0
#endif
#if SPOT_COUNT > 1
uniform sampler2D u_cookie1;
#define SPOT1 spot(u_cookie1, v_cookie[1])
#else
#define SPOT1 1.0
#endif
#if SPOT_COUNT > 2
uniform sampler2D u_cookie2;
#define SPOT2 spot(u_cookie2, v_cookie[2])
#else
#define SPOT2 1.0
#endif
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
  e += u_colors[0] * (texture2D(u_map0, v_st[0].xy).r * SPOT0);
#endif
#if LIGHT_COUNT > 1
  e += u_colors[1] * (texture2D(u_map1, v_st[0].zw).r * SPOT1);
#endif
#if LIGHT_COUNT > 2
  e += u_colors[2] * (texture2D(u_map2, v_st[1].xy).r * SPOT2);
#endif
#if LIGHT_COUNT > 3
  e += u_colors[3] * texture2D(u_map3, v_st[1].zw).r;
#endif
#if LIGHT_COUNT > 4
  e += u_colors[4] * texture2D(u_map4, v_st[2].xy).r;
#endif
#if LIGHT_COUNT > 5
  e += u_colors[5] * texture2D(u_map5, v_st[2].zw).r;
#endif
#if LIGHT_COUNT > 6
  e += u_colors[6] * texture2D(u_map6, v_st[3].xy).r;
#endif
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  gl_FragColor = vec4(albedo * e, 1.0);
}
