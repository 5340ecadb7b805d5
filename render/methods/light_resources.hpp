#pragma once
// The light maps and light shapes that modulate, accumulate and the planned
// methods share (docs/architecture.md, "Light-map math"): the caches, which maps
// the scene will use, and which (surface, light) pairs they can draw.
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "platform/display.hpp"
#include "platform/result.hpp"
#include "model/scene.hpp"
#include "gl/light_map.hpp"
#include "gl/light_shapes.hpp"
#include "gl/state_cache.hpp"
#include "lighting/scene_frame.hpp"
#include "lighting/texgen.hpp"

namespace lucent::render {

class LightResources {
 public:
  LightResources(const Scene& scene, StateCache& cache, std::vector<std::string>& warnings)
      : scene_(scene), cache_(cache), warnings_(warnings) {}
  // Makes the caches and records every map a light will use over its whole
  // orbit, so the budget is chosen before anything is planned. The textures
  // are made on the first frame that draws one (ensureMaps).
  Status init(const Caps& caps, const GlExt& ext, const LightMapDesc& maps, const ShapeDesc& shapes,
              const SceneFrame& now);

  LightMapCache& maps() { return *maps_; }
  const LightMapCache* mapCache() const { return maps_ ? &*maps_ : nullptr; }
  bool mapsBuilt() const { return maps_built_; }
  // Out of GPU memory even at the smallest size: the lights the maps would
  // draw go per pixel.
  bool mapsFailed() const { return maps_failed_; }
  void ensureMaps();
  // The map placed light `p` on surface s reads; null when there is none
  // (the budget or the GL said no). A mix the orbit samples missed is made
  // now, once, if it fits the budget.
  const LightMapCache::Entry* mapFor(std::size_t surface, const LightOnSurface& p);
  // U / a for a light on a surface (see latticeFit), remembered per pair
  // while its mix and extent stay the same (static lights, level orbits).
  double fittedExtent(int surface, int light, const LightOnSurface& p, const LightMapCache::Entry& map);
  // mapCanDraw at the maps' size, without the budget.
  bool mapFits(const LightOnSurface& p, const glm::dvec3& albedo) const;

  LightShapeCache& shapes() { return *shapes_; }
  const LightShapeCache* shapeCache() const { return shapes_ ? &*shapes_ : nullptr; }
  // A cookie, table or volume could not be made: spots and curved pieces
  // go per pixel from then on.
  bool shapesFailed() const { return shapes_failed_; }
  void markShapesFailed() { shapes_failed_ = true; }

  // 2D maps plus cookies, radial tables and volumes.
  std::size_t bytes() const { return (maps_ ? maps_->bytes() : 0) + (shapes_ ? shapes_->bytes() : 0); }

 private:
  // Builds what the maps lack; false (with a warning) when the GL could not.
  bool buildMaps();

  const Scene& scene_;
  StateCache& cache_;
  std::vector<std::string>& warnings_;
  std::optional<LightMapCache> maps_;
  bool maps_built_ = false;
  bool maps_failed_ = false;
  std::size_t map_notes_ = 0;  // maps_->notes() already in warnings_
  std::optional<LightShapeCache> shapes_;
  bool shapes_failed_ = false;
  struct FitMemo {
    Mix mix;
    double needed_u = -1, a = 1;
  };
  std::unordered_map<std::uint64_t, FitMemo> fits_;
};

}  // namespace lucent::render
