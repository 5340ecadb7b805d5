#version 100
// Renderer::present: the frame target drawn over a window's viewport.
attribute vec3 a_position;  // clip space, z 0
attribute vec2 a_uv;
varying mediump vec2 v_uv;

void main() {
  v_uv = a_uv;
  gl_Position = vec4(a_position.xy, 0.0, 1.0);
}
