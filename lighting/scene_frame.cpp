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
  kept_.resize(scene_.lights.size());
  for (std::size_t l = 0; l < lights_.size(); ++l) {
    const Light& light = scene_.lights[l];
    LightKept& kept = kept_[l];
    if (!(kept.has_reach && kept.color == light.color && kept.attenuation == light.attenuation)) {
      kept.has_reach = true, kept.color = light.color, kept.attenuation = light.attenuation;
      kept.reach = influenceRadius(light, eps_);
    }
    glm::dvec3 position = light.position;
    if (light.orbit.enabled) {
      if (!(kept.has_basis && kept.axis == light.orbit.axis))
        kept.has_basis = true, kept.axis = light.orbit.axis, kept.basis = orbitBasis(light.orbit.axis);
      position = orbitPositionAt(light.orbit, kept.basis, frame);
    }
    lights_[l] = {position, kept.reach, maxChannel(light.color)};
  }
}

}  // namespace lucent::render
