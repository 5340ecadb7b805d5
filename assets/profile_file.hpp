#pragma once
// Device cost profiles as JSON (docs/planner.md, "Costs"): what `lucent
// calibrate` writes and `--profile` reads. Strict as scene files are: an
// unknown key, a missing one, or a number that is not finite and >= 0 is
// "FILE: KEY: problem" (ErrorKind::input, exit 3).
#include <string>

#include "model/cost_profile.hpp"
#include "platform/result.hpp"

namespace lucent::assets {

Result<render::CostProfile> loadProfile(const std::string& path);
Result<render::CostProfile> parseProfile(const std::string& text, const std::string& path);
// The profile as JSON text, one key a line, as loadProfile reads it.
std::string profileJson(const render::CostProfile& profile);

}  // namespace lucent::assets
