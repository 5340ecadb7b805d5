#pragma once
// Which GL context is current on this thread, as a token that is never
// reused. A GL name remembers the token it was made under and is deleted only
// while that context is current: after a context is lost and replaced, the
// old names are dropped without deleting what now has the same number in the
// new context.
#include <cstdint>

namespace lucent {

// 0 when no lucent context is current.
std::uint64_t currentContextToken();
void setCurrentContextToken(std::uint64_t token);
// A fresh token for a newly created context.
std::uint64_t newContextToken();

}  // namespace lucent
