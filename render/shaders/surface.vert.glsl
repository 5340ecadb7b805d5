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

void main() {
  v_world = a_position;
  v_normal = a_normal;
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
