#pragma once
// Per-frame scene data (docs/architecture.md, "Per-frame scene data"): what
// the planner and every method read of the scene at one frame. Built once a
// frame from the scene as it is then, so an edit between frames (a light's
// colour, position or attenuation, through View) is seen by all of them
// alike. Pure CPU, no GL.
#include <cstddef>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "model/scene.hpp"
#include "lighting/texgen.hpp"

namespace lucent::render {

class SceneFrame {
 public:
  // Surfaces do not move: their frames and bounds are made here, once.
  explicit SceneFrame(const Scene& scene);

  // The lights at `frame` (orbits move them), as the scene holds them now.
  void update(int frame);
  int frame() const { return frame_; }

  // The cut-off per light (negligibleFor): what the lights leave out past
  // it stays within the accuracy goals where a few dozen overlap, not where
  // thousands do (20 000 over one floor: 1.6 levels at a point,
  // docs/planner.md, "Where this stands").
  double cutoff() const { return eps_; }
  const glm::dvec3& position(std::size_t light) const { return lights_[light].position; }
  // Where the light's largest contribution falls below cutoff().
  double reach(std::size_t light) const { return lights_[light].reach; }
  double brightest(std::size_t light) const { return lights_[light].brightest; }

  const SurfaceFrame& surfaceFrame(std::size_t surface) const { return frames_[surface]; }
  // Centre and radius of a sphere holding the surface (boundingSphere).
  const std::pair<glm::dvec3, double>& bounds(std::size_t surface) const { return bounds_[surface]; }

 private:
  struct LightNow {
    glm::dvec3 position{0};
    double reach = 0;
    double brightest = 0;
  };
  // What update keeps of a light from frame to frame, with what it was
  // made from: an orbit's basis and the light's reach change only when the
  // light is edited (20 000 orbiting lights: an eighth of update's instructions).
  struct LightKept {
    bool has_basis = false, has_reach = false;
    glm::dvec3 axis{0};
    OrbitBasis basis;
    glm::dvec3 color{0}, attenuation{0};
    double reach = 0;
  };
  const Scene& scene_;
  int frame_ = -1;
  double eps_ = 0;
  std::vector<LightNow> lights_;
  std::vector<LightKept> kept_;
  std::vector<SurfaceFrame> frames_;
  std::vector<std::pair<glm::dvec3, double>> bounds_;
};

}  // namespace lucent::render
