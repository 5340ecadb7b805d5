#pragma once
// `lucent bench --corpus N --seed S -o docs/accuracy.md`: N scenes of the
// random corpus (docs/corpus.md) from seed S on, every lit method against
// `reference`, on three devices (this driver; a GLES2-minimum device; a
// Mali-400-class one, the minimums without fragment highp). Writes the
// distributions of per-scene p99.9 and max, the scenes over each method's
// bound (docs/accuracy.md states them), light-map bytes and how often
// auto's estimate holds; --csv keeps every (scene, method, device) row,
// --surface-csv every surface of those (its figures and the plan's estimate).
#include <cstdint>
#include <string>

namespace lucent::tools {

struct CorpusOptions {
  int count = 0;
  std::uint64_t seed = 0;
  std::string output;  // Markdown
  std::string csv;     // optional: one row per device x scene x method
  std::string surface_csv;  // optional: one row per device x scene x method x surface
  std::string chart;   // optional: CHART.png (and .svg) by tools/corpus_chart.py
  std::string size = "320x192";
  std::string root = ".";  // where assets/ and ../shared/data are found
  int map_size = 0;        // 0: the renderer's default (for the accuracy-for-memory table)
  double map_budget_kib = 0;  // 0: the renderer's default
  bool many = false;       // the many-lights tier
  std::string scenes_dir;  // optional: each scene file written there
  std::string devices = "all";  // all, or one of driver, minimum, mali400
};

int runCorpus(const CorpusOptions& opt);

}  // namespace lucent::tools
