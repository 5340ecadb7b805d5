#pragma once
// `lucent calibrate -o PROFILE.json`: measures, on the running driver, the
// costs auto prices plans with (model/cost_profile.hpp; docs/planner.md,
// "Costs") from frames of small synthetic scenes, timed to glFinish.
#include <string>

#include "platform/frame_size.hpp"

namespace lucent::tools {

struct CalibrateOptions {
  std::string output;  // PROFILE.json
  std::string size = defaultSizeText();
  int frames = 21;     // timed frames per measurement (medians)
};

// Exit code as docs/architecture.md, "Errors and exit codes".
int runCalibrate(const CalibrateOptions& opt);

}  // namespace lucent::tools
