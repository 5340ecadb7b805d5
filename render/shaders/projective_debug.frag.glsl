#version 100
// A spot's cookie lookup as colour, for the GL test that holds projective
// texgen and texture2DProj to their definitions: red is texture2DProj of
// the cookie at (s, t, q) where q > 0, green whether q > 0.
precision mediump float;
uniform sampler2D u_cookie0;
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec3 v_cookie[1];
#else
varying mediump vec3 v_cookie[1];
#endif

void main() {
  float front = float(v_cookie[0].z > 0.0);
  gl_FragColor = vec4(texture2DProj(u_cookie0, v_cookie[0]).r * front, front, 0.0, 1.0);
}
