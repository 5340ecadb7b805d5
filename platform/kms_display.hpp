#pragma once
#include "platform/display.hpp"

namespace lucent {

// GBM/KMS with no compositor: a gbm_surface scanned out on a connector's
// CRTC with page flips, paced by their vertical-blank events. The CRTC's
// previous configuration is restored when the display is destroyed.
Result<std::unique_ptr<Display>> createKmsDisplay(const DisplayDesc& desc);

}  // namespace lucent
