#pragma once
// Every surface with every light, per pixel or per vertex: reference,
// reference_mediump and vertex (render/methods/reference.cpp).
#include "platform/result.hpp"
#include "gl/program_table.hpp"

namespace lucent::render {

class FrameContext;

// Lights [begin, end) over every surface (end -1: every light), `per_pass`
// a pass: the pass of light 0 writes ambient plus its lights (and depth),
// later ones add theirs on the same fragments.
Status drawLitPasses(FrameContext& ctx, ProgramKind kind, int per_pass, int begin = 0, int end = -1);

}  // namespace lucent::render
