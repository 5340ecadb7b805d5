#pragma once
// One unit per method or family of methods (docs/architecture.md,
// "Methods"). Each owns its state and draws through the renderer's
// FrameContext; the table in lighting/method.cpp says which unit makes
// each method (MethodInfo::unit), and makeMethodUnit makes it.
#include <cstddef>
#include <memory>

#include "platform/result.hpp"
#include "lighting/method.hpp"

namespace lucent::render {

class FrameContext;
struct Plan;

// What a unit holds or did last, for the renderer's accessors.
struct MethodReport {
  const Plan* plan = nullptr;            // planned: the last frame's plan
  std::size_t merged_bytes = 0;          // planned: merged textures and their scratch target
  bool merged_half = false;              // planned: merged irradiance in RGBA16F
  std::size_t buffer_bytes = 0;          // vertex buffers: planned's batch quads, vertex's tessellation
};

class MethodUnit {
 public:
  explicit MethodUnit(FrameContext& ctx) : ctx_(ctx) {}
  virtual ~MethodUnit() = default;
  MethodUnit(const MethodUnit&) = delete;
  MethodUnit& operator=(const MethodUnit&) = delete;
  // Draws this frame with `method` (one of the unit's) into the context's
  // target, after FrameContext::beginFrame.
  virtual Status draw(Method method) = 0;
  virtual void report(MethodReport&) const {}

 protected:
  FrameContext& ctx_;
};

// The unit `unit` names, built on ctx (its programs, buffers); made once
// per renderer, in MethodUnitKind order, when the renderer is.
Result<std::unique_ptr<MethodUnit>> makeMethodUnit(MethodUnitKind unit, FrameContext& ctx);

// Each unit's maker (render/methods/<unit>.cpp).
Result<std::unique_ptr<MethodUnit>> makeUnlit(FrameContext& ctx);
Result<std::unique_ptr<MethodUnit>> makeReference(FrameContext& ctx);
Result<std::unique_ptr<MethodUnit>> makeModulate(FrameContext& ctx);
Result<std::unique_ptr<MethodUnit>> makeAccumulate(FrameContext& ctx);
Result<std::unique_ptr<MethodUnit>> makeVertex(FrameContext& ctx);
Result<std::unique_ptr<MethodUnit>> makePlanned(FrameContext& ctx);

}  // namespace lucent::render
