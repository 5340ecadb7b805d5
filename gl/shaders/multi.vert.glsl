#version 100
// `multi`: LIGHT_COUNT lights in one pass. Emulated object-linear texgen for
// each (two dot products a light), packed two lights to a varying vec4 so 7
// lights fit GLES 2.0's 8 varying vectors with the uv. The first SPOT_COUNT
// lights are projective spots: projective texgen (s, t, q) = (M p).xyw into
// their cookies, one varying vec3 each.
#ifndef SPOT_COUNT
#define SPOT_COUNT 0
#endif
invariant gl_Position;
uniform highp mat4 u_view_proj;
#if LIGHT_COUNT > 0
#define PAIRS ((LIGHT_COUNT + 1) / 2)
uniform highp vec4 u_texgen[2 * LIGHT_COUNT];  // rows s, t per light
varying highp vec4 v_st[PAIRS];
#endif
#include "spot_texgen.inc.glsl"
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying highp vec2 v_uv;

void main() {
  vec4 p = vec4(a_position, 1.0);
#if LIGHT_COUNT > 0
  for (int i = 0; i < LIGHT_COUNT / 2; ++i)
    v_st[i] = vec4(dot(u_texgen[4 * i], p), dot(u_texgen[4 * i + 1], p),
                   dot(u_texgen[4 * i + 2], p), dot(u_texgen[4 * i + 3], p));
#if LIGHT_COUNT - 2 * (LIGHT_COUNT / 2) == 1
  v_st[PAIRS - 1] = vec4(dot(u_texgen[2 * LIGHT_COUNT - 2], p), dot(u_texgen[2 * LIGHT_COUNT - 1], p),
                         0.0, 0.0);
#endif
#endif
  spotTexgen(p);
  v_uv = a_uv;
  gl_Position = u_view_proj * p;
}
