#include "render/frame_stats.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace lucent::render {

FrameTimes summarizeFrameTimes(std::vector<double> ms) {
  FrameTimes t;
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  t.median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  t.min = ms.front();
  t.max = ms.back();
  return t;
}

std::string toJson(const FrameStats& s) {
  nlohmann::ordered_json j;
  j["method"] = s.method;
  j["rendered_method"] = s.rendered_method;
  j["width"] = s.width;
  j["height"] = s.height;
  j["frames"] = s.frames;
  j["timed_frames"] = s.timed_frames;
  j["frame_ms"] = {{"median", s.frame_ms.median}, {"min", s.frame_ms.min}, {"max", s.frame_ms.max}};
  j["passes"] = s.passes;
  j["draw_calls"] = s.draw_calls;
  j["program_changes"] = s.program_changes;
  j["texture_binds"] = s.texture_binds;
  j["state_changes"] = s.state_changes;
  j["fragments_shaded"] = s.fragments_shaded;
  j["texture_bytes"] = s.texture_bytes;
  j["light_map_bytes"] = s.light_map_bytes;
  j["light_maps"] = s.light_maps;
  j["map_size"] = s.map_size;
  j["map_format"] = s.map_format;
  j["fallback_passes"] = s.fallback_passes;
  j["target_bytes"] = s.target_bytes;
  j["gl_renderer"] = s.gl_renderer;
  j["gl_version"] = s.gl_version;
  j["target"] = s.target;
  j["fragment_highp"] = s.fragment_highp;
  j["precision"] = s.precision;
  return j.dump(2) + "\n";
}

}  // namespace lucent::render
