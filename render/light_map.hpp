#pragma once
// The light-map cache: a few canonical falloff maps, one per lattice point of
// the simplex of mixes that the scene's (surface, light) pairs need, created
// once and kept resident. Each map's extent U is the largest any of its users
// needs, capped at max_u.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "platform/caps.hpp"
#include "platform/result.hpp"
#include "render/gl_object.hpp"
#include "render/light_math.hpp"
#include "render/state_cache.hpp"

namespace lucent::render {

// automatic: half-float luminance where OES_texture_half_float_linear exists
// (drivers filter it in float, so its error is the same across drivers and
// architectures, and its range holds very bright lights), else 8-bit.
enum class MapFormat { automatic, l8, f16 };
const char* mapFormatName(MapFormat f);
std::optional<MapFormat> parseMapFormat(std::string_view name);

struct LightMapDesc {
  int size = 0;             // texels per side, power of two; 0: by format
  MapFormat format = MapFormat::automatic;
  int lattice_steps = 0;    // simplex lattice resolution; 0: kDefaultSteps
  double max_u = 0;         // largest extent in u; 0: kDefaultMaxU
  // Measured to meet the accuracy goals: f16 at 128 matches l8 at 256.
  static constexpr int kDefaultSizeF16 = 128;
  static constexpr int kDefaultSizeL8 = 256;
  static constexpr int kDefaultSteps = 16;
  static constexpr double kDefaultMaxU = 256;
};

class LightMapCache {
 public:
  struct Entry {
    LatticePoint point;
    Mix mix;
    double u = 0;       // the map covers u in [-U, U]
    MapFormat format = MapFormat::l8;  // l8 or f16
    Texture texture;
  };

  // Validates the descriptor. Without OES_texture_half_float_linear every
  // map is l8 (format() says what is in use: l8, f16 or automatic = mixed).
  static Result<LightMapCache> create(const Caps& caps, const LightMapDesc& desc);

  // Before build(): records that a light with this mix needs extent u.
  void require(const Mix& mix, double needed_u);
  // Creates the textures for every required lattice point (binds go
  // through the state cache, so its view of unit 0 stays true).
  Status build(StateCache& cache);

  // The map for a mix (its nearest lattice point), or null if never required.
  const Entry* lookup(const Mix& mix) const;

  const std::vector<Entry>& entries() const { return entries_; }
  std::size_t bytes() const { return bytes_; }
  int count() const { return static_cast<int>(entries_.size()); }
  int size() const { return desc_.size; }
  MapFormat format() const { return desc_.format; }  // l8 or f16 once created
  bool halfFloatAvailable() const { return f16_available_; }
  const LightMapDesc& desc() const { return desc_; }
  // What build() changed to fit (smaller maps after GL_OUT_OF_MEMORY).
  const std::vector<std::string>& notes() const { return notes_; }
  static constexpr int kMinSize = 16;

 private:
  LightMapDesc desc_;
  bool f16_available_ = false;
  std::vector<double> needed_;       // per dense lattice index; 0 = unused
  std::vector<int> entry_of_;        // dense lattice index -> entries_ or -1
  std::vector<Entry> entries_;
  std::size_t bytes_ = 0;
  std::vector<std::string> notes_;
};

}  // namespace lucent::render
