#version 100
// Shared by reference and unlit: world-space geometry, one view-projection.
// Invariant so every pass of a method lands on the same depth (GL_EQUAL).
invariant gl_Position;
uniform highp mat4 u_view_proj;
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
attribute vec2 a_ab;  // the surface's (a, b): merged textures
varying highp vec3 v_world;
varying mediump vec3 v_normal;
varying highp vec2 v_uv;
#ifdef TEXTURE_SPACE
// merged: TEXTURE_SPACE draws the surface's quad into its own texture
// ((a, b) becomes the position; the albedo uv is (a, b) * scale there);
// MERGED_DRAW draws it on screen, sampling that texture at (a, b).
uniform highp vec2 u_uv_scale;
// The texture has a ring of one texel past the quad on every side (so its
// edge filters like the albedo's REPEAT does): the quad's corners go to the
// texture's corners, and world position and uv reach out by u_border texels
// of (a, b) along the quad's edges u_edge_u, u_edge_v.
uniform highp vec2 u_border;
uniform highp vec3 u_edge_u;
uniform highp vec3 u_edge_v;
#endif
#ifdef MERGED_DRAW
uniform highp vec4 u_ab_map;  // (a, b) -> texture: xy scale, zw offset
varying highp vec2 v_ab;
#endif

void main() {
  v_world = a_position;
  v_normal = a_normal;
#ifdef TEXTURE_SPACE
  vec2 out_by = u_border * (2.0 * a_ab - 1.0);
  v_world = a_position + out_by.x * u_edge_u + out_by.y * u_edge_v;
  v_uv = a_uv + out_by * u_uv_scale;
  gl_Position = vec4(a_ab * 2.0 - 1.0, 0.0, 1.0);
#elif defined(MERGED_DRAW)
  v_uv = a_uv;
  v_ab = a_ab * u_ab_map.xy + u_ab_map.zw;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
#else
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
#endif
}
