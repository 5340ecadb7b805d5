#version 100
// Shared by reference and unlit: world-space geometry, one view-projection.
// Invariant so every pass of a method lands on the same depth (GL_EQUAL).
invariant gl_Position;
uniform highp mat4 u_view_proj;
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying highp vec3 v_world;
varying mediump vec3 v_normal;
varying highp vec2 v_uv;
#if defined(TEXTURE_SPACE) || defined(MERGED_DRAW)
// merged: a_uv holds the quad's (a, b) parameters; the albedo uv is
// (a, b) * scale. TEXTURE_SPACE draws the surface into its own texture
// ((a, b) becomes the position); MERGED_DRAW draws it on screen.
uniform highp vec2 u_uv_scale;
#endif
#ifdef MERGED_DRAW
varying highp vec2 v_ab;
#endif

void main() {
  v_world = a_position;
  v_normal = a_normal;
#ifdef TEXTURE_SPACE
  v_uv = a_uv * u_uv_scale;
  gl_Position = vec4(a_uv * 2.0 - 1.0, 0.0, 1.0);
#elif defined(MERGED_DRAW)
  v_uv = a_uv * u_uv_scale;
  v_ab = a_uv;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
#else
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
#endif
}
