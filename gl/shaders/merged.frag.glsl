#version 100
// merged: one pass per surface. The surface's merged texture holds its
// irradiance E = ambient + lights (divided by the headroom in 8-bit), and
// the albedo comes from its own texture, so its detail is not resampled;
// or (BAKED) the final albedo x E.
precision mediump float;
uniform vec3 u_base_color;
uniform sampler2D u_texture;
uniform sampler2D u_light;    // merged E / headroom, over the quad's (a, b)
uniform float u_headroom;
#include "precision.inc.glsl"
varying BEST_PRECISION vec2 v_uv;
varying BEST_PRECISION vec2 v_ab;

void main() {
#ifdef BAKED
  // The texture holds albedo x E already (base colours, or texels aligned
  // with the albedo texture's): one fetch, like unlit.
  gl_FragColor = vec4(texture2D(u_light, v_ab).rgb * u_headroom, 1.0);
#else
  vec3 albedo = u_base_color * texture2D(u_texture, v_uv).rgb;
  vec3 e = texture2D(u_light, v_ab).rgb * u_headroom;
  gl_FragColor = vec4(albedo * e, 1.0);
#endif
}
