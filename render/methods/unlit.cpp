// unlit: albedo alone, the floor every method's frame time is measured against.
#include "render/methods/frame_context.hpp"
#include "render/methods/method_unit.hpp"

namespace lucent::render {

namespace {

class Unlit final : public MethodUnit {
 public:
  using MethodUnit::MethodUnit;
  Status draw(Method) override {
    ctx_.cache.setBlend({});
    ctx_.drawSurfaces(ctx_.unlitProgram());
    return {};
  }
};

}  // namespace

Result<std::unique_ptr<MethodUnit>> makeUnlit(FrameContext& ctx) {
  return std::unique_ptr<MethodUnit>(std::make_unique<Unlit>(ctx));
}

}  // namespace lucent::render
