// Projective spots, shared by multi and radial: the first SPOT_COUNT lights
// of a pass have a cookie each, SPOT0..SPOT2 their spot terms (1.0 for the
// others). Included after the precision statement.
// (GLSL ES 1.00 has no token pasting: one line per cookie.)
#if SPOT_COUNT > 0
#include "precision.inc.glsl"
varying BEST_PRECISION vec3 v_cookie[SPOT_COUNT];
uniform sampler2D u_cookie0;
// The spot term from a cookie at (s/q, t/q), which holds max(0, cos)^exponent
// (its stored quadrant, read at |s/q - 1/2| and |t/q - 1/2|, scaled to the
// quadrant's [0, 1]); the cone's edge, a step the texels would blur, is
// tested here exactly on the projected coordinate (it lies at radius
// COOKIE_EDGE of the cookie for every spot); q <= 0 is behind the light.
float spot(sampler2D cookie, BEST_PRECISION vec3 c) {
  BEST_PRECISION vec2 st = c.xy / c.z - 0.5;
  return texture2D(cookie, abs(st) * 2.0).r * float(dot(st, st) <= COOKIE_EDGE * COOKIE_EDGE) * float(c.z > 0.0);
}

#define SPOT0 spot(u_cookie0, v_cookie[0])
#else
#define SPOT0 1.0
#endif
#if SPOT_COUNT > 1
uniform sampler2D u_cookie1;
#define SPOT1 spot(u_cookie1, v_cookie[1])
#else
#define SPOT1 1.0
#endif
#if SPOT_COUNT > 2
uniform sampler2D u_cookie2;
#define SPOT2 spot(u_cookie2, v_cookie[2])
#else
#define SPOT2 1.0
#endif
