#version 100
// `radial` and `volume` (docs/architecture.md, "Other light models"): any geometry. Per light the
// light-relative v = (p - L) / R, which stays within [-1, 1] where the light
// reaches, so the fragment shader needs no highp (VOLUME: the volume's
// coordinate v / 2 + 0.5). LAMBERT_VERTEX: Lambert's term per vertex, in w.
// The first SPOT_COUNT lights are projective spots, as in multi.
#ifndef SPOT_COUNT
#define SPOT_COUNT 0
#endif
invariant gl_Position;
uniform highp mat4 u_view_proj;
uniform highp vec4 u_light_rel[LIGHT_COUNT];  // xyz: L; w: 1 / R (VOLUME: 1 / 2R)
#ifdef LAMBERT_VERTEX
varying mediump vec4 v_rel[LIGHT_COUNT];
#else
varying mediump vec3 v_rel[LIGHT_COUNT];
varying mediump vec3 v_normal;
#endif
#include "spot_texgen.inc.glsl"
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying highp vec2 v_uv;

void main() {
  vec4 p = vec4(a_position, 1.0);
  for (int i = 0; i < LIGHT_COUNT; ++i) {
    vec3 v = (a_position - u_light_rel[i].xyz) * u_light_rel[i].w;
#ifdef VOLUME
    vec3 c = v + 0.5;
#else
    vec3 c = v;
#endif
#ifdef LAMBERT_VERTEX
    v_rel[i] = vec4(c, max(dot(a_normal, -normalize(v)), 0.0));
#else
    v_rel[i] = c;
#endif
  }
#ifndef LAMBERT_VERTEX
  v_normal = a_normal;
#endif
  spotTexgen(p);
  v_uv = a_uv;
  gl_Position = u_view_proj * p;
}
