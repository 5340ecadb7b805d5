#version 100
// `multi`: albedo * (ambient + the sum of LIGHT_COUNT map fetches), summed in
// the shader (one 8-bit rounding for all of them). LIGHT_COUNT 0 is the
// ambient base pass.
precision mediump float;
uniform vec3 u_ambient;  // the base pass only; 0 on light passes
uniform vec3 u_base_color;
uniform sampler2D u_texture;
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec2 v_uv;
#else
varying mediump vec2 v_uv;
#endif
#if LIGHT_COUNT > 0
#define PAIRS ((LIGHT_COUNT + 1) / 2)
uniform sampler2D u_maps[LIGHT_COUNT];  // canonical map per light
uniform vec3 u_colors[LIGHT_COUNT];     // c / D0 per light, times its fade
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec4 v_st[PAIRS];
#else
varying mediump vec4 v_st[PAIRS];
#endif
#endif

void main() {
  vec3 e = u_ambient;
#if LIGHT_COUNT > 0
  for (int i = 0; i < LIGHT_COUNT / 2; ++i) {
    e += u_colors[2 * i] * texture2D(u_maps[2 * i], v_st[i].xy).r;
    e += u_colors[2 * i + 1] * texture2D(u_maps[2 * i + 1], v_st[i].zw).r;
  }
#if LIGHT_COUNT - 2 * (LIGHT_COUNT / 2) == 1
  e += u_colors[LIGHT_COUNT - 1] * texture2D(u_maps[LIGHT_COUNT - 1], v_st[PAIRS - 1].xy).r;
#endif
#endif
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  gl_FragColor = vec4(albedo * e, 1.0);
}
