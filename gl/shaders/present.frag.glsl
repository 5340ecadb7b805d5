#version 100
// The frame's texels as they are (nearest), so a window shows the frame
// lucent measured.
precision mediump float;
uniform sampler2D u_texture;
varying mediump vec2 v_uv;

void main() {
  gl_FragColor = texture2D(u_texture, v_uv);
}
