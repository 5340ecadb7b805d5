#include "lighting/scene_frame.hpp"

#include "lighting/light_math.hpp"

namespace lucent::render {

SceneFrame::SceneFrame(const Scene& scene) : scene_(scene), eps_(negligibleFor(scene.lights.size())) {
  frames_.reserve(scene.surfaces.size());
  bounds_.reserve(scene.surfaces.size());
  for (const Surface& s : scene.surfaces) {
    frames_.push_back(render::surfaceFrame(s.quad));
    bounds_.push_back(boundingSphere(s));  // a curved piece's visits every vertex: once
  }
}

void SceneFrame::update(int frame) {
  frame_ = frame;
  lights_.resize(scene_.lights.size());
  for (std::size_t l = 0; l < lights_.size(); ++l) {
    const Light& light = scene_.lights[l];
    lights_[l] = {lightPositionAt(light, frame), influenceRadius(light, eps_), maxChannel(light.color)};
  }
}

}  // namespace lucent::render
