#version 100
// The lighting contract (docs/architecture.md) per fragment. HIGHP is defined where the device has
// fragment highp; without it this runs in mediump and says so in the stats.
// LIGHT_COUNT is the number of lights in this pass (a variant per count).
#include "float_precision.inc.glsl"

uniform vec3 u_ambient;      // ambient on the first pass, 0 on later ones
uniform vec3 u_base_color;
#ifdef LIGHT_PASS
uniform vec3 u_floor;
uniform vec3 u_scale;
#endif
#ifdef MERGE_ALBEDO
uniform float u_out_scale;  // merged: 1 / headroom, unclamped before the target
#endif
uniform sampler2D u_texture;  // 1x1 white when the material has none
uniform vec2 u_texture_size;  // texels
#include "lighting.inc.glsl"

varying vec3 v_world;
varying vec3 v_normal;
varying vec2 v_uv;

// Bilinear filtering in shader precision: four fetches at texel centres
// (where GL_LINEAR's weights are 0, so each returns its texel exactly) mixed
// with float weights. Hardware filter weights have as few as 8 fractional
// bits, which is up to a level of error the reference must not carry.
vec3 albedoTexel(vec2 uv) {
#ifdef HIGHP
  vec2 x = uv * u_texture_size - 0.5;
  vec2 i = floor(x);
  vec2 f = x - i;
  vec2 c = (i + 0.5) / u_texture_size;
  vec2 d = 1.0 / u_texture_size;
  vec3 a = mix(texture2D(u_texture, c).rgb, texture2D(u_texture, c + vec2(d.x, 0.0)).rgb, f.x);
  vec3 b = mix(texture2D(u_texture, c + vec2(0.0, d.y)).rgb, texture2D(u_texture, c + d).rgb, f.x);
  return mix(a, b, f.y);
#else
  return texture2D(u_texture, uv).rgb;
#endif
}

void main() {
  vec3 n = normalize(v_normal);
  vec3 e = u_ambient + sumLights(v_world, n);
#ifdef LIGHT_PASS
  // The per-pixel fallback inside a light-map method (spot lights): the
  // lights alone, shaped like a light-map pass: floor + scale * E.
  gl_FragColor = vec4(u_floor + u_scale * e, 1.0);
#elif defined(MERGE_ALBEDO)
  // merged: albedo x E over the headroom; clamping texels before they are
  // filtered would darken edges where the light saturates.
  gl_FragColor = vec4(u_base_color * albedoTexel(v_uv) * e * u_out_scale, 1.0);
#else
  vec3 albedo = u_base_color * albedoTexel(v_uv);
  gl_FragColor = vec4(clamp(albedo * e, 0.0, 1.0), 1.0);
#endif
}
