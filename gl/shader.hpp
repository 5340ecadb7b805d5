#pragma once
// Programs built from embedded #version 100 sources plus #define variants.
#include <string>

#include "platform/result.hpp"
#include "gl/gl_object.hpp"

namespace lucent::render {

// Attribute locations shared by every program (bound before linking).
// a_ab: the surface's (a, b) parameters, for merged textures.
enum Attrib : GLuint { kAttribPosition = 0, kAttribNormal = 1, kAttribUv = 2, kAttribAb = 3 };

struct ProgramDesc {
  const char* vertex = nullptr;    // embedded file name
  const char* fragment = nullptr;  // embedded file name
  std::string defines;             // "#define X 1\n" lines, the variant
  // The device's uniform vectors per stage (0: not checked). A program whose
  // uniforms need more, counted as GLSL ES 1.00 Appendix A allows at most
  // (a row per vector or scalar, matrices a row per column, samplers apart),
  // is refused: a driver with more room (llvmpipe) would link what a
  // Mali-400 may not.
  int max_vertex_vectors = 0;
  int max_fragment_vectors = 0;
};

// Uniform rows a linked program's stage uses, over the uniforms whose names
// appear in that stage's source (see ProgramDesc).
int uniformRows(GLuint program, const std::string& stage_source);

// Replaces `#include "name"` lines with the embedded file `name` (and its own).
std::string withIncludes(const std::string& source, int depth = 0);

// Inserts `defines` after the #version line of `source`.
std::string withDefines(const std::string& source, const std::string& defines);

// Compiles and links; a failure reports the file, the variant and the log.
Result<ProgramObject> buildProgram(const ProgramDesc& desc);

}  // namespace lucent::render
