#version 100
precision mediump float;
uniform vec3 u_base_color;
uniform sampler2D u_texture;
varying mediump vec3 v_light;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_uv;

void main() {
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  gl_FragColor = vec4(clamp(albedo * v_light, 0.0, 1.0), 1.0);
}
