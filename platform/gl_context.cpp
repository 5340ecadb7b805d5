#include "platform/gl_context.hpp"

#include <atomic>

namespace lucent {

namespace {
thread_local std::uint64_t tCurrent = 0;
std::atomic<std::uint64_t> gNext{1};
}  // namespace

std::uint64_t currentContextToken() { return tCurrent; }
void setCurrentContextToken(std::uint64_t token) { tCurrent = token; }
std::uint64_t newContextToken() { return gNext.fetch_add(1); }

}  // namespace lucent
