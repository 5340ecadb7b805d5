#version 100
// A batch of map lights (docs/planner.md, "Batches"): each light's footprint
// quad on its surface, with its map coordinates and colour per vertex in the
// surface vertices' slots (a_uv: the map's s, t; a_normal: c / D0). Texgen
// is affine in the plane, so the interpolated coordinates are the texgen's.
uniform highp mat4 u_view_proj;
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying highp vec2 v_st;
varying mediump vec3 v_color;

void main() {
  v_st = a_uv;
  v_color = a_normal;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
