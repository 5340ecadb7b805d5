#version 100
// Writes the emulated texgen coordinates as colour, for the GL test that
// holds lightmap.vert.glsl to OpenGL's object-linear definition.
precision mediump float;
#ifdef GL_FRAGMENT_PRECISION_HIGH
varying highp vec2 v_st;
#else
varying mediump vec2 v_st;
#endif

void main() {
  gl_FragColor = vec4(v_st, 0.0, 1.0);
}
