#include "assets/profile_file.hpp"

#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>

#include "assets/file_bytes.hpp"

namespace lucent::assets {

namespace {

// Every number of a profile, by its key; `later`: added after profiles were
// first written, so an older file lacks it (docs/planner.md, "Costs").
struct Cost {
  const char* name;
  double render::CostProfile::* field;
  bool later = false;
};
constexpr Cost kCosts[] = {
    {"pass_us", &render::CostProfile::pass_us},
    {"draw_us", &render::CostProfile::draw_us},
    {"fragment_ns", &render::CostProfile::fragment_ns},
    {"blend_ns", &render::CostProfile::blend_ns},
    {"fetch_ns", &render::CostProfile::fetch_ns},
    {"dependent_fetch_ns", &render::CostProfile::dependent_fetch_ns},
    {"pixel_fragment_ns", &render::CostProfile::pixel_fragment_ns},
    {"pixel_light_ns", &render::CostProfile::pixel_light_ns},
    {"merge_texel_ns", &render::CostProfile::merge_texel_ns},
    {"radial_fragment_ns", &render::CostProfile::radial_fragment_ns, true},
    {"radial_light_ns", &render::CostProfile::radial_light_ns, true},
    {"buffer_light_ns", &render::CostProfile::buffer_light_ns, true},
};
constexpr std::size_t kMaxProfileBytes = 1 << 16;

}  // namespace

Result<render::CostProfile> parseProfile(const std::string& text, const std::string& path) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return inputError(path + ": not a JSON object (a cost profile)");
  render::CostProfile p;
  for (const auto& [key, value] : j.items()) {
    if (key == "name") {
      if (!value.is_string()) return inputError(path + ": name: not a string");
      p.name = value.get<std::string>();
      continue;
    }
    bool known = false;
    for (const auto& [name, field, later] : kCosts)
      if (key == name) {
        known = true;
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0)
          return inputError(path + ": " + key + ": not a finite number >= 0");
        p.*field = value.get<double>();
      }
    if (!known) return inputError(path + ": " + key + ": unknown key");
  }
  for (const auto& [name, field, later] : kCosts)
    if (!j.contains(name))
      return inputError(path + ": " + name + ": missing" + (later ? " (calibrate again: older profiles lack it)" : ""));
  if (!j.contains("name")) return inputError(path + ": name: missing");
  return p;
}

Result<render::CostProfile> loadProfile(const std::string& path) {
  auto text = readFileBytes(path, kMaxProfileBytes);
  if (!text) return text.error();
  return parseProfile(*text, path);
}

std::string profileJson(const render::CostProfile& profile) {
  nlohmann::ordered_json j;
  j["name"] = profile.name;
  for (const auto& [name, field, later] : kCosts) j[name] = std::round(profile.*field * 1000.0) / 1000.0;
  return j.dump(1) + "\n";
}

}  // namespace lucent::assets
