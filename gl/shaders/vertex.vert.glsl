#version 100
// The `vertex` method: the lighting contract (docs/architecture.md) per vertex, as OpenGL 1.x
// fixed-function lighting did, on tessellated quads. LIGHT_COUNT per pass.
invariant gl_Position;
uniform highp mat4 u_view_proj;
uniform vec3 u_ambient;
#include "lighting.inc.glsl"
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
varying mediump vec3 v_light;
varying highp vec2 v_uv;

void main() {
  vec3 n = normalize(a_normal);
  vec3 e = u_ambient + sumLights(a_position, n);
  v_light = e;
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
