#pragma once
// Every surface with every light, per pixel or per vertex: reference,
// reference_mediump and vertex (render/methods/reference.cpp).
#include "platform/result.hpp"
#include "gl/program_table.hpp"

namespace lucent::render {

class FrameContext;

// All lights over every surface, `per_pass` a pass: pass 0 writes ambient
// plus its lights, later ones add theirs on the same fragments.
Status drawLitPasses(FrameContext& ctx, ProgramKind kind, int per_pass);

}  // namespace lucent::render
