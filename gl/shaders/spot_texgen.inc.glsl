// Projective texgen for the first SPOT_COUNT lights of a pass (multi and
// radial): (s, t, q) = (M p).xyw into each spot's cookie. Declarations here,
// spotTexgen(p) in main.
#if SPOT_COUNT > 0
uniform highp mat4 u_projector[SPOT_COUNT];
varying highp vec3 v_cookie[SPOT_COUNT];
#endif
void spotTexgen(vec4 p) {
#if SPOT_COUNT > 0
  for (int i = 0; i < SPOT_COUNT; ++i) v_cookie[i] = (u_projector[i] * p).xyw;
#endif
}
