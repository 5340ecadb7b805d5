#version 100
// Albedo only: the floor no lit method can beat.
#ifdef HIGHP
precision highp float;
#else
precision mediump float;
#endif
uniform vec3 u_base_color;
uniform sampler2D u_texture;
varying vec3 v_world;
varying vec3 v_normal;
varying vec2 v_uv;

void main() {
  gl_FragColor = vec4(u_base_color * texture2D(u_texture, v_uv).rgb, 1.0);
}
