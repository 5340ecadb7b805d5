// The lighting contract's sum over lights (docs/architecture.md), shared by reference (per fragment) and
// vertex (per vertex). Included after the precision statement; LIGHT_COUNT
// is the number of lights in this pass.
#if LIGHT_COUNT > 0
uniform vec4 u_light_position[LIGHT_COUNT];  // xyz; w = 1 for a spot
uniform vec4 u_light_color[LIGHT_COUNT];     // rgb; w = spot exponent
uniform vec4 u_light_atten[LIGHT_COUNT];     // kc, kl, kq; w = cos(cutoff)
uniform vec4 u_light_dir[LIGHT_COUNT];       // unit spot direction; w = window (WINDOW)
#endif

vec3 sumLights(vec3 p, vec3 n) {
  vec3 e = vec3(0.0);
#if LIGHT_COUNT > 0
  for (int i = 0; i < LIGHT_COUNT; ++i) {
    vec3 to_light = u_light_position[i].xyz - p;
    float d = length(to_light);
    vec3 l = to_light / d;
    float ndotl = max(dot(n, l), 0.0);
    vec4 k = u_light_atten[i];
    float spot = 1.0;
    if (u_light_position[i].w > 0.5) {
      float c = dot(-l, u_light_dir[i].xyz);
      // max() keeps pow() defined; exponent 0 gives 1 inside the cone.
      spot = c >= k.w ? pow(max(c, 1e-6), u_light_color[i].w) : 0.0;
    }
#ifdef WINDOW
    // A near light split between a merge and a per-pixel pass (docs/planner.md,
    // "Near lights"): w > 0 keeps its far field, w < 0 the rest; the two sum to it.
    float w = u_light_dir[i].w;
    if (w != 0.0) {
      float t = smoothstep(0.5 * abs(w), abs(w), d);
      spot *= w > 0.0 ? t : 1.0 - t;
    }
#endif
    e += u_light_color[i].rgb * (spot * ndotl / (k.x + k.y * d + k.z * d * d));
  }
#endif
  return e;
}
