#version 100
// Emulated object-linear texgen: two dot products with the object-space
// position (the folded planes and texture matrix of lighting/texgen.hpp).
invariant gl_Position;
uniform highp mat4 u_view_proj;
uniform highp vec4 u_texgen_s;
uniform highp vec4 u_texgen_t;
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying highp vec2 v_st;

void main() {
  vec4 p = vec4(a_position, 1.0);
  v_st = vec2(dot(u_texgen_s, p), dot(u_texgen_t, p));
  gl_Position = u_view_proj * p;
}
