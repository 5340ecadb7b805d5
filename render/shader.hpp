#pragma once
// Programs built from embedded #version 100 sources plus #define variants.
#include <string>

#include "platform/result.hpp"
#include "render/gl_object.hpp"

namespace lucent::render {

// Attribute locations shared by every program (bound before linking).
// a_ab: the surface's (a, b) parameters, for merged textures.
enum Attrib : GLuint { kAttribPosition = 0, kAttribNormal = 1, kAttribUv = 2, kAttribAb = 3 };

struct ProgramDesc {
  const char* vertex = nullptr;    // embedded file name
  const char* fragment = nullptr;  // embedded file name
  std::string defines;             // "#define X 1\n" lines, the variant
};

// Replaces `#include "name"` lines with the embedded file `name`.
std::string withIncludes(const std::string& source);

// Inserts `defines` after the #version line of `source`.
std::string withDefines(const std::string& source, const std::string& defines);

// Compiles and links; a failure reports the file, the variant and the log.
Result<ProgramObject> buildProgram(const ProgramDesc& desc);

}  // namespace lucent::render
