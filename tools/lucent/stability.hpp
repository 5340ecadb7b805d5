#pragma once
// `lucent bench --stability CASES.json -o TABLE.md`: the stability table of
// docs/architecture.md, "Where methods fail". Every case scene is rendered by every method and
// measured against `reference` (99.9th percentile and max, 8-bit levels),
// twice: on this driver as it is, and as a GLES2-minimum device
// (LUCENT_GLES2_MINIMUMS, half-float and the other optional extensions
// hidden), so a user can read off which method to trust on theirs.
#include <string>

#include "platform/frame_size.hpp"

namespace lucent::tools {

struct StabilityOptions {
  std::string cases;   // {"cases": [{"name", "scene", "why"}]}, scenes relative to it
  std::string output;  // Markdown
  std::string size = defaultSizeText();
};

// Exit code as docs/architecture.md, "Errors and exit codes".
int runStability(const StabilityOptions& opt);

}  // namespace lucent::tools
