#version 100
// accumulate's final multiply when light was summed in a half-float light
// buffer: albedo times the light at this pixel.
precision mediump float;
uniform vec3 u_base_color;
uniform sampler2D u_texture;
uniform sampler2D u_light;   // RGBA16F, one texel per pixel
uniform vec2 u_inv_size;
varying vec3 v_world;
varying vec3 v_normal;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_uv;

void main() {
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  vec3 light = texture2D(u_light, gl_FragCoord.xy * u_inv_size).rgb;
  gl_FragColor = vec4(clamp(albedo * light, 0.0, 1.0), 1.0);
}
