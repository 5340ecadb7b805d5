#version 100
// `radial` and `volume`: albedo * (ambient + sum of lights), each light one
// dependent fetch from its N x 1 falloff table at r^2 = dot(v, v) (VOLUME:
// one fetch from its falloff volume), times Lambert's term from the
// interpolated normal (LAMBERT_VERTEX: from the vertices), times the spot's
// cookie for the first SPOT_COUNT lights. mediump throughout: v is within
// [-1, 1].
#ifdef VOLUME
#extension GL_OES_texture_3D : enable
#define SAMPLER sampler3D
#else
#define SAMPLER sampler2D
#endif
#ifndef SPOT_COUNT
#define SPOT_COUNT 0
#endif
precision mediump float;
#ifdef VOLUME
precision mediump sampler3D;  // sampler3D has no default precision
#endif
uniform vec3 u_ambient;
uniform vec3 u_base_color;
uniform sampler2D u_texture;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_uv;
uniform vec3 u_colors[LIGHT_COUNT];  // colour / A per light, times its fade
#ifdef LAMBERT_VERTEX
varying mediump vec4 v_rel[LIGHT_COUNT];
#else
varying mediump vec3 v_rel[LIGHT_COUNT];
varying mediump vec3 v_normal;
#endif
#include "spot.inc.glsl"
#define SPOT3 1.0
#define SPOT4 1.0
#define SPOT5 1.0
#if LIGHT_COUNT > 0
uniform SAMPLER u_map0;
#endif
#if LIGHT_COUNT > 1
uniform SAMPLER u_map1;
#endif
#if LIGHT_COUNT > 2
uniform SAMPLER u_map2;
#endif
#if LIGHT_COUNT > 3
uniform SAMPLER u_map3;
#endif
#if LIGHT_COUNT > 4
uniform SAMPLER u_map4;
#endif
#if LIGHT_COUNT > 5
uniform SAMPLER u_map5;
#endif

// One light: the falloff fetch and Lambert's term.
#ifdef VOLUME
#define FALLOFF(map, c) texture3D(map, c).r
#define RELATIVE(c) (2.0 * (c) - 1.0)
#else
#define FALLOFF(map, c) texture2D(map, vec2(dot(c, c), 0.5)).r
#define RELATIVE(c) (c)
#endif
#ifdef LAMBERT_VERTEX
#define LAMBERT(i) v_rel[i].w
#else
#define LAMBERT(i) lambert(RELATIVE(v_rel[i].xyz), n)
#endif

float lambert(vec3 v, vec3 n) {
  // max(0, dot(n, l)) with l = -v / |v|; v is short only near the light.
  return max(dot(n, -v), 0.0) * inversesqrt(max(dot(v, v), 1e-4));
}

void main() {
#ifndef LAMBERT_VERTEX
  vec3 n = normalize(v_normal);
#endif
  vec3 e = u_ambient;
#if LIGHT_COUNT > 0
  e += u_colors[0] * (FALLOFF(u_map0, v_rel[0].xyz) * LAMBERT(0) * SPOT0);
#endif
#if LIGHT_COUNT > 1
  e += u_colors[1] * (FALLOFF(u_map1, v_rel[1].xyz) * LAMBERT(1) * SPOT1);
#endif
#if LIGHT_COUNT > 2
  e += u_colors[2] * (FALLOFF(u_map2, v_rel[2].xyz) * LAMBERT(2) * SPOT2);
#endif
#if LIGHT_COUNT > 3
  e += u_colors[3] * (FALLOFF(u_map3, v_rel[3].xyz) * LAMBERT(3) * SPOT3);
#endif
#if LIGHT_COUNT > 4
  e += u_colors[4] * (FALLOFF(u_map4, v_rel[4].xyz) * LAMBERT(4) * SPOT4);
#endif
#if LIGHT_COUNT > 5
  e += u_colors[5] * (FALLOFF(u_map5, v_rel[5].xyz) * LAMBERT(5) * SPOT5);
#endif
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  gl_FragColor = vec4(albedo * e, 1.0);
}
