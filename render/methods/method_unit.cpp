#include "render/methods/method_unit.hpp"

namespace lucent::render {

Result<std::unique_ptr<MethodUnit>> makeMethodUnit(MethodUnitKind unit, FrameContext& ctx) {
  switch (unit) {
    case MethodUnitKind::unlit: return makeUnlit(ctx);
    case MethodUnitKind::reference: return makeReference(ctx);
    case MethodUnitKind::modulate: return makeModulate(ctx);
    case MethodUnitKind::accumulate: return makeAccumulate(ctx);
    case MethodUnitKind::vertex: return makeVertex(ctx);
    case MethodUnitKind::planned: return makePlanned(ctx);
  }
  return makeUnlit(ctx);  // not reached: every kind has a case
}

}  // namespace lucent::render
