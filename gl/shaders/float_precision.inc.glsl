// The default float precision of the shaders that may run in highp: highp
// where the renderer defines HIGHP (the device has fragment highp and the
// variant asks for it, gl/program_table.cpp), else mediump.
#ifdef HIGHP
precision highp float;
#else
precision mediump float;
#endif
