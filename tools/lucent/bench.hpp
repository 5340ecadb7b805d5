#pragma once
// `lucent bench`: every method swept against the settings that trade speed
// for accuracy, each row timed interleaved with its unlit and reference
// twins and measured against the reference (docs/architecture.md, "Measuring").
#include <string>
#include <vector>

#include "platform/frame_size.hpp"
#include "platform/result.hpp"

namespace lucent::tools {

struct BenchOptions {
  std::vector<std::string> scenes;
  std::string output;       // RESULTS.csv
  std::string chart;        // CHART.png (and .svg beside it), drawn by tools/chart.py
  std::string size = defaultSizeText();
  bool quick = false;       // a short sweep (minutes, not tens of minutes)
  int frames = 0;           // timed frames per row; 0: 5 quick, 41 full
  std::vector<int> lights;  // the lights sweep's counts; empty: 1, 2, 4, ... (1, 8, 64, ... quick)
  double map_budget_kib = 0;  // light-map memory of every row; 0: the renderer's default
  // Cost profiles: every row plans with the first (none: the built-in
  // one), and a "profile" row of auto a scene with each.
  std::vector<std::string> profiles;
  std::vector<std::string> sweeps;  // only these sweeps' rows ("default", "lights", "profile", ...); empty: all
};

// The CSV's columns, in order.
const std::vector<std::string>& benchColumns();

// Runs tools/SCRIPT_NAME (chart.py, corpus_chart.py) on a CSV: CHART.png
// and CHART.svg.
Status drawChart(const std::string& script_name, const std::string& csv, const std::string& chart);

// Exit code as docs/architecture.md, "Errors and exit codes": 0, 2 usage, 3 bad scene, 4 platform/GL.
int runBench(const BenchOptions& opt);

}  // namespace lucent::tools
