#version 100
// The `vertex` method: DESIGN section 2 per vertex, as OpenGL 1.x
// fixed-function lighting did, on tessellated quads. LIGHT_COUNT per pass.
invariant gl_Position;
uniform highp mat4 u_view_proj;
uniform vec3 u_ambient;
#if LIGHT_COUNT > 0
uniform vec4 u_light_position[LIGHT_COUNT];  // xyz; w = 1 for a spot
uniform vec4 u_light_color[LIGHT_COUNT];     // rgb; w = spot exponent
uniform vec4 u_light_atten[LIGHT_COUNT];     // kc, kl, kq; w = cos(cutoff)
uniform vec4 u_light_dir[LIGHT_COUNT];
#endif
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying mediump vec3 v_light;
varying highp vec2 v_uv;

void main() {
  vec3 n = normalize(a_normal);
  vec3 e = u_ambient;
#if LIGHT_COUNT > 0
  for (int i = 0; i < LIGHT_COUNT; ++i) {
    vec3 to_light = u_light_position[i].xyz - a_position;
    float d = length(to_light);
    vec3 l = to_light / d;
    float ndotl = max(dot(n, l), 0.0);
    vec4 k = u_light_atten[i];
    float spot = 1.0;
    if (u_light_position[i].w > 0.5) {
      float c = dot(-l, u_light_dir[i].xyz);
      spot = c >= k.w ? pow(max(c, 1e-6), u_light_color[i].w) : 0.0;
    }
    e += u_light_color[i].rgb * (spot * ndotl / (k.x + k.y * d + k.z * d * d));
  }
#endif
  v_light = e;
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
