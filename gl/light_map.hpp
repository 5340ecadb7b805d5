#pragma once
// The light-map cache: a few canonical falloff maps, one per (lattice point
// of the simplex of mixes, extent class) that the scene's (surface, light)
// pairs need, created once and kept resident. Extent classes step by
// kExtentRatio, so every use reads a map whose extent U is at most that much
// larger than it needs (capped at max_u): its footprint always spans most of
// the map's texels (docs/accuracy.md, "Map extents").
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "platform/caps.hpp"
#include "platform/result.hpp"
#include "gl/gl_object.hpp"
#include "lighting/light_math.hpp"
#include "gl/state_cache.hpp"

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
  // Resident bytes of 2D maps at most; 0: kDefaultBudget. A use that no map
  // within the budget serves is lit per pixel (docs/accuracy.md, "Map
  // memory"): a scene of many distinct falloffs costs time, not memory.
  std::size_t budget = 0;
  // The finer tier's maps (twice size, for the few lights size does not
  // filter) have a budget of their own beside it, so that one of them
  // cannot crowd out the maps of many lights: in `budget`, seed 5013 of
  // the corpus took 7% longer. 0: kDefaultFineBudget, one f16 map.
  std::size_t fine_budget = 0;
  // Off: a use past the budget is lit per pixel, never drawn from a
  // half-size spare map (docs/map_sizes.md, "Spare maps").
  bool no_spares = false;
  static constexpr std::size_t kDefaultFineBudget = 32 * 1024;
  // Eight full-size f16 quadrants (the 256 KiB of eight whole maps before
  // maps were stored as quadrants: the same maps, a quarter of the bytes).
  static constexpr std::size_t kDefaultBudget = 64 * 1024;
  // Measured to meet the accuracy goals: f16 at 128 matches l8 at 256.
  // (Over 300 corpus scenes 64 f16 has 4 auto scenes over the bound against
  // 128's 3, at a third of the median memory: docs/map_sizes.md.)
  static constexpr int kDefaultSizeF16 = 128;
  static constexpr int kDefaultSizeL8 = 256;
  static constexpr int kDefaultSteps = 16;
  static constexpr double kDefaultMaxU = 256;
  // Extent classes U_k = kMinExtent * kExtentRatio^k.
  static constexpr double kMinExtent = 0.25;
  static constexpr double kExtentRatio = kMapExtentRatio;
};

class LightMapCache {
 public:
  struct Entry {
    LatticePoint point;
    int size = 0;  // texels a side: the cache's size, a half or a quarter of it, or twice it (the finer tier)
    Mix mix;
    double u = 0;       // the map covers u in [-U, U]
    MapFormat format = MapFormat::l8;  // l8 or f16
    Texture texture;
  };

  // Validates the descriptor. Without OES_texture_half_float_linear every
  // map is l8 (format() says what is in use: l8, f16 or automatic = mixed).
  static Result<LightMapCache> create(const Caps& caps, const LightMapDesc& desc);

  // Before choose(): records that a light with this mix and brightness
  // (b = c / D0 times the surface's albedo, per channel: what its filtering
  // error and saturation are measured in) needs extent u on a surface.
  void require(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim = 1);
  // Chooses the maps the required uses read, as few and small as serve
  // them all, then drops those that serve fewest uses per byte until the
  // chosen ones fit the budget. No GL: what serves() answers from now on.
  void choose();
  // Whether a map is (or will be) made for this use; a new use takes a map
  // of its own if it still fits the budget.
  bool admit(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim = 1);
  // choose(), then creates the textures of the chosen maps (binds go
  // through the state cache, so its view of unit 0 stays true).
  Status build(StateCache& cache);

  // The map for a use (its mix's nearest lattice point, the extent class
  // that holds needed_u), or null if never required.
  const Entry* lookup(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim = 1) const;
  // The extent classes a use may read: from the smallest that holds its
  // needed u to the largest whose texel spacing keeps the map's filtering
  // error within kFilterLevels (where the light is not saturated).
  // Maps come in size tiers: the cache's size n, n/2 and n/4 (at least
  // kMinSize); a smaller one serves the uses whose lights its texels
  // still filter within kFilterLevels. And a finer tier, 2n (where the
  // device's textures are that large), which serves only the uses whose
  // lights n does not filter (mapFiltersAt) and 2n does: a bright light
  // near its surface, which would else be drawn per pixel
  // (docs/map_sizes.md, "The finer tier").
  static constexpr int kTiers = 4;
  static constexpr int kFineTier = 3;
  struct Use {
    int point = 0;  // dense lattice index
    int lo = 0;
    int hi[kTiers] = {0, -1, -1, -1};  // per tier; below lo: that tier cannot serve it
    // Where the budget holds no map of those: the half-size tier at class
    // lo, if its filtering model stays within kSpareLevels there, else -1.
    int spare = -1;
  };
  Use useOf(const Mix& mix, double needed_u, const glm::dvec3& brightness, double dim = 1) const;
  // A larger class than needed must keep its filtering error (see
  // mapFilterLevels) within this.
  static constexpr double kFilterLevels = 0.5;
  // A use may read a coarser lattice point's map where that map's shape
  // misses its light by at most this (levels at its peak brightness).
  static constexpr double kShareLevels = 0.5;
  // A spare's filtering model (mapFilterLevels, the peak's worst texel
  // cell) at most this. At mapCanDraw's own 16 (kMapFilterPixelLevels)
  // spares took the corpus' seed 15 from p99.9 1 to 6 on llvmpipe; at 4
  // no scene of the 400 of docs/map_sizes.md, "Spare maps", went past
  // its bound, and goal_room_orbit's uses all fit the default budget.
  static constexpr double kSpareLevels = 4.0;

  const std::vector<Entry>& entries() const { return entries_; }
  std::size_t bytes() const { return bytes_; }
  std::size_t budget() const { return desc_.budget; }
  // Uses choose() or admit() refused for the budget (each time asked).
  std::uint64_t refused() const { return refused_; }
  // Uses the budget held only in a spare (half-size) map (each time asked).
  std::uint64_t spared() const { return spared_; }
  int count() const { return static_cast<int>(entries_.size()); }
  int size() const { return desc_.size; }
  // The finer tier's size (twice size()), or 0 where the device's
  // GL_MAX_TEXTURE_SIZE holds no map that large.
  int fineSize() const { return fine_ok_ ? 2 * desc_.size : 0; }
  MapFormat format() const { return desc_.format; }  // l8 or f16 once created
  bool halfFloatAvailable() const { return f16_available_; }
  const LightMapDesc& desc() const { return desc_; }
  // What build() changed to fit (smaller maps after GL_OUT_OF_MEMORY).
  const std::vector<std::string>& notes() const { return notes_; }
  static constexpr int kMinSize = 16;

 private:
  LightMapDesc desc_;
  bool f16_available_ = false;
  bool fine_ok_ = false;
  int tierSize(int tier) const { return tier == kFineTier ? 2 * desc_.size : desc_.size >> tier; }
  double extentOf(int k) const;
  static int classOf(double u);  // the smallest class holding u >= kMinExtent
  std::size_t slotOf(int point, int k, int tier) const {
    return (std::size_t(point) * classes_ + k) * kTiers + tier;
  }
  // The entry a use reads: the smallest made class in [lo, hi], or -1.
  int entryFor(const Use& u) const;
  int classes_ = 0;                  // extent classes up to max_u
  std::vector<Use> pending_;         // required, not yet given a class
  std::vector<std::uint8_t> needed_;  // per slot (lattice point, class, tier): to be made
  std::vector<int> entry_of_;        // slot -> entries_ or -1
  // Uses already resolved, by their exact inputs: the renderer looks its
  // maps up per (surface, light) every frame.
  struct Key {
    double wc, wl, u, r, g, b, dim;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  mutable std::unordered_map<Key, Use, KeyHash> uses_;
  static constexpr std::size_t kMaxRememberedUses = 1 << 14;
  // The slot choose() or admit() would make a use: the smallest tier that
  // serves it, at that tier's largest class; and whether one already does.
  std::size_t slotFor(const Use& u) const;
  bool served(const Use& u) const;
  // served(), or its spare slot is needed or made.
  bool servedOrSpared(const Use& u) const;
  std::size_t spareSlot(const Use& u) const { return slotOf(u.point, u.lo, u.spare); }
  std::size_t slotBytes(std::size_t slot) const;
  bool isFine(std::size_t slot) const { return int(slot % kTiers) == kFineTier; }
  // A slot chosen to be made, or made.
  bool taken(std::size_t slot) const { return needed_[slot] || entry_of_[slot] >= 0; }
  std::vector<Entry> entries_;
  std::size_t bytes_ = 0;
  std::size_t chosen_bytes_ = 0;  // of the slots needed or made
  std::size_t fine_bytes_ = 0;    // the same, of the finer tier's
  std::uint64_t refused_ = 0;
  std::uint64_t spared_ = 0;
  std::vector<std::string> notes_;
};

}  // namespace lucent::render
